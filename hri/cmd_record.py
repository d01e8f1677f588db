"""Commands ``hri record``, ``hri replay`` (and ``--check``), ``hri log info`` and ``hri log export``.

See docs/recording.md. Exit codes: 0 success (``--check``: outputs identical), 1 outputs differ,
2 the file or the arguments cannot be used, 3 the check could not run.
"""

from __future__ import annotations

import json
import logging
import os
import sys
import threading
from pathlib import Path

from .recording.reader import Recording, RecordingError
from .recording.selection import KeyFilter, SelectionError, Window, parse_bound


def register(sub, add_common) -> None:
    r = sub.add_parser("record", help="record every key into an MCAP file until Ctrl-C")
    r.add_argument("file", help="MCAP file to write (an existing one is kept as FILE.N.mcap)")
    r.add_argument("--duration", type=float, help="stop after this many wall seconds")
    r.add_argument("--flush", type=float, help="finish a chunk after at most this many seconds (default 1)")
    r.add_argument("--chunk-kib", type=float, help="finish a chunk at this size in KiB (default 256)")
    add_common(r)
    r.set_defaults(func=cmd_record)

    p = sub.add_parser("replay", help="publish a recording back on the bus; --check compares outputs")
    p.add_argument("file")
    pace = p.add_mutually_exclusive_group()
    pace.add_argument("--speed", type=float, default=1.0, help="multiple of the recorded speed (default 1)")
    pace.add_argument("--fast", action="store_true",
                      help="as fast as the services keep up (lockstep: wait for each tick's acks)")
    p.add_argument("--only", action="append", metavar="PATTERN", help="replay only keys matching (repeatable)")
    p.add_argument("--exclude", action="append", metavar="PATTERN", help="do not replay keys matching (repeatable)")
    p.add_argument("--from", dest="start", metavar="TIME|LABEL", help="start at this simulation time or label")
    p.add_argument("--to", dest="end", metavar="TIME|LABEL", help="stop after this simulation time or label")
    p.add_argument("--with-acks", action="store_true", help="also replay the recorded sync/ack messages")
    p.add_argument("--check", action="store_true",
                   help="replay the inputs into freshly started services and compare their outputs")
    p.add_argument("--services", help="--check: comma-separated services to start (default: from the recording)")
    p.add_argument("--logs", help="--check: keep the services' logs in this directory")
    p.add_argument("--save", help="--check: also write what the replayed services published into this MCAP file")
    p.add_argument("--ack-timeout", type=float, default=None,
                   help="seconds to wait for a tick's acks (default 30; --check: 120, a check is not a race)")
    add_common(p)
    p.set_defaults(func=cmd_replay)

    lg = sub.add_parser("log", help="inspect or export a recording")
    lsub = lg.add_subparsers(dest="log_command", required=True, metavar="ACTION")
    li = lsub.add_parser("info", help="channels, counts, time range, schemas, damage")
    li.add_argument("file")
    li.add_argument("--json", action="store_true")
    li.set_defaults(func=cmd_log_info)
    le = lsub.add_parser("export", help="messages of some keys as JSON lines or CSV")
    le.add_argument("file")
    le.add_argument("--key", action="append", metavar="PATTERN", help="key pattern (repeatable; default all)")
    le.add_argument("--exclude", action="append", metavar="PATTERN")
    le.add_argument("--format", choices=["jsonl", "csv"], default="jsonl")
    le.add_argument("--output", "-o", help="file to write (default stdout)")
    le.add_argument("--from", dest="start", metavar="TIME|LABEL")
    le.add_argument("--to", dest="end", metavar="TIME|LABEL")
    le.set_defaults(func=cmd_log_export)


def _err(text: str) -> int:
    print(f"hri: {text}", file=sys.stderr)
    return 2


def _open(path: str) -> Recording:
    return Recording(path)


def _ns(rec: Recording) -> str:
    return rec.start_metadata.get("namespace", "hri")


# -- record ---------------------------------------------------------------------------------------
def cmd_record(args) -> int:
    from services.recorder.adapter import RecorderService

    from .cli import settings_from, setup_logging
    from .service import run

    s = settings_from(args)
    setup_logging(s.log_level)
    os.environ["HRI_RECORD_OUTPUT"] = args.file
    if args.flush is not None:
        os.environ["HRI_RECORD_FLUSH"] = str(args.flush)
    if args.chunk_kib is not None:
        os.environ["HRI_RECORD_CHUNK_KIB"] = str(args.chunk_kib)
    stop = threading.Event()
    if args.duration is not None:
        timer = threading.Timer(args.duration, stop.set)
        timer.daemon = True
        timer.start()
    return run(RecorderService, s, stop=stop)


# -- replay ---------------------------------------------------------------------------------------
def _selection(args, rec: Recording, keys_attr: str = "only") -> tuple[KeyFilter, Window]:
    ns = _ns(rec)
    keys = KeyFilter.of(ns, getattr(args, keys_attr, None), getattr(args, "exclude", None))
    window = Window(parse_bound(args.start, rec, ns, "--from"), parse_bound(args.end, rec, ns, "--to"))
    return keys, window


def cmd_replay(args) -> int:
    from .cli import settings_from, setup_logging

    try:
        rec = _open(args.file)
        keys, window = _selection(args, rec)
    except (RecordingError, SelectionError) as exc:
        return _err(str(exc))
    if args.check:
        return _check(args, rec, keys, window)
    from .bus import ZenohBus
    from .recording.replay import Replayer, describe

    s = settings_from(args)
    setup_logging(s.log_level)
    ns = _ns(rec)
    if ns != s.namespace:
        print(f"note: the recording uses namespace '{ns}'; its keys are replayed as recorded", file=sys.stderr)
    stop = threading.Event()
    if threading.current_thread() is threading.main_thread():
        import signal

        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
    speed = 0.0 if args.fast else args.speed
    if speed <= 0 and not args.fast:
        return _err("--speed must be > 0 (use --fast for as fast as the services keep up)")
    try:
        with ZenohBus("replay", s) as bus:
            running = (lambda: bus.alive_services(timeout=1.0)) if speed == 0 else None
            r = Replayer(bus, ns, speed=speed, keys=keys, window=window, with_acks=args.with_acks,
                         running=running, ack_timeout=args.ack_timeout or 30.0, stop=stop)
            stats = r.run(rec.messages())
            bus.wait_idle(2.0)
    except Exception as exc:  # no router, ...
        return _err(f"replay failed: {exc}")
    print(describe(stats))
    for line in rec.problems():
        print(f"warning: {rec.path}: {line}", file=sys.stderr)
    return 0


def _check(args, rec: Recording, keys: KeyFilter, window: Window) -> int:
    from .recording.check import CheckError, report, run_check

    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    services = [x.strip() for x in args.services.split(",") if x.strip()] if args.services else None
    try:
        result = run_check(rec.path, services=services, keys=keys, window=window, ack_timeout=args.ack_timeout or 120.0,
                           log_dir=Path(args.logs) if args.logs else None,
                           save=Path(args.save) if args.save else None)
    except RecordingError as exc:
        return _err(str(exc))
    except (CheckError, KeyError) as exc:
        print(f"hri replay --check: {exc}", file=sys.stderr)
        return 3
    code = report(result)
    if code == 0 and not args.logs:
        import shutil

        shutil.rmtree(result.log_dir, ignore_errors=True)
    return code


# -- log ------------------------------------------------------------------------------------------
def cmd_log_info(args) -> int:
    from .recording.logtools import info

    try:
        i = info(_open(args.file))
    except RecordingError as exc:
        return _err(str(exc))
    print(json.dumps(i.as_dict(), indent=2) if args.json else i.render())
    return 0


def cmd_log_export(args) -> int:
    from .recording.logtools import export, select

    try:
        rec = _open(args.file)
        keys, window = _selection(args, rec, keys_attr="key")
    except (RecordingError, SelectionError) as exc:
        return _err(str(exc))
    out = open(args.output, "w", newline="") if args.output else sys.stdout
    try:
        n, _ = export(select(rec, keys, window), args.format, out)
    except BrokenPipeError:  # e.g. piped into head
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    finally:
        if args.output:
            out.close()
    print(f"exported {n} messages" + (f" to {args.output}" if args.output else ""), file=sys.stderr)
    for line in rec.problems():
        print(f"warning: {rec.path}: {line}", file=sys.stderr)
    return 0


__all__ = ["register"]
