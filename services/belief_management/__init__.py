"""The `belief_management` service (see hri/dataflow.py for what it consumes and produces)."""
