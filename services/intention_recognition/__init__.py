"""The `intention_recognition` service (see hri/dataflow.py for what it consumes and produces)."""
