"""Recording and replay of the bus: MCAP files of every key (issue 6, architecture section 4).

Pure modules (no Zenoh): :mod:`.writer` (MCAP writer with zstd chunks and a bounded loss window),
:mod:`.reader` (a reader that recovers what is intact in truncated or corrupted files),
:mod:`.selection` (key patterns and time/label windows), :mod:`.diff` (key-by-key comparison of
recorded and replayed outputs), :mod:`.logtools` (``hri log info`` / ``hri log export``).
:mod:`.replay` paces recorded messages onto any bus; :mod:`.check` runs the determinism check
against freshly started services (it starts processes, so it is the one non-pure module).
"""

from .reader import Damage, Recorded, Recording, RecordingError
from .writer import RecordingWriter

__all__ = ["Damage", "Recorded", "Recording", "RecordingError", "RecordingWriter"]
