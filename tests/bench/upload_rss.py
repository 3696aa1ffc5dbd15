#!/usr/bin/python3
"""RSS of a real exomapd while parallel uploads stream (docs/benchmarks.md, "Uploads").

Starts build/bin/exomapd on a scratch store, opens UPLOADS uploads at once, each a session
of KEYFRAMES keyframes of about MB/KEYFRAMES MiB (most of it the keyframe's cloud), lets
every upload send all its keyframes and hold its stream open, samples the daemon's RSS,
then ends the streams and reads the daemon's peak (VmHWM). Prints one line per figure.

  /usr/bin/python3 tests/bench/upload_rss.py [--uploads 8] [--mb 32] [--keyframes 4]
      [--exomapd build/bin/exomapd]

Needs Debian's python3-grpcio and python3-protobuf (as tests/server/security_test.py).
"""

import argparse
import os
import shutil
import sys
import tempfile
import threading
import time
import uuid

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tests", "server"))


def status_kib(pid, field):
    with open("/proc/%d/status" % pid) as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError("no %s in /proc/%d/status" % (field, pid))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--uploads", type=int, default=8)
    parser.add_argument("--mb", type=int, default=32, help="MiB per upload")
    parser.add_argument("--keyframes", type=int, default=4)
    parser.add_argument("--exomapd", default=os.path.join(ROOT, "build", "bin", "exomapd"))
    args = parser.parse_args()
    scratch = tempfile.mkdtemp(prefix="exomap-upload-rss-")
    os.environ.setdefault("EXOMAPD", args.exomapd)
    os.environ.setdefault("EXOMAP_PROTO_DIR", os.path.join(ROOT, "proto"))
    os.environ.setdefault("EXOMAP_PY_GEN_DIR", os.path.join(scratch, "gen"))
    import grpc
    import security_test
    import call_limits_test as fixtures
    security_test.EXOMAPD = args.exomapd
    methods = {m.path: m for m in security_test.generate_and_load_methods()}
    upload = methods[fixtures.UPLOAD]
    daemon = security_test.Daemon(
        scratch, "calls:\n  max_uploads: %d\n  max_streams: %d\n"
        "  upload_idle_timeout_seconds: 600\n" % (args.uploads, args.uploads + 4))
    try:
        pid = daemon.process.pid
        baseline = status_kib(pid, "VmRSS")
        cloud_bytes = (args.mb << 20) // args.keyframes
        streams, futures = [], []
        with grpc.insecure_channel(daemon.address, options=[
                ("grpc.max_send_message_length", 256 << 20)]) as channel:
            send = channel.stream_unary(upload.path,
                                        request_serializer=upload.request.SerializeToString,
                                        response_deserializer=upload.response.FromString)
            sent = threading.Semaphore(0)
            for _ in range(args.uploads):
                session_id = str(uuid.uuid4())
                messages = [fixtures.header_message(upload.request, session_id, args.keyframes)]
                messages += [fixtures.keyframe_message(upload.request, v, cloud_bytes)
                             for v in range(args.keyframes)]
                stream = fixtures.HeldStream(messages)

                def counted(stream=stream, last=len(messages) - 1):
                    """The stream's messages; tells `sent` when gRPC asks past the last."""
                    for i, message in enumerate(stream):
                        yield message
                        if i == last:
                            sent.release()
                streams.append(stream)
                futures.append(send.future(counted(), timeout=600))
            for _ in range(args.uploads):
                sent.acquire()
            # gRPC has taken every message; sample while the daemon receives the rest.
            held_peak = baseline
            for _ in range(40):
                held_peak = max(held_peak, status_kib(pid, "VmRSS"))
                time.sleep(0.1)
            for stream in streams:
                stream.release()
            codes = []
            for future in futures:
                try:
                    future.result()
                    codes.append("OK")
                except grpc.RpcError as error:
                    codes.append("%s %s" % (error.code().name, error.details()[:120]))
        after = status_kib(pid, "VmRSS")
        peak = status_kib(pid, "VmHWM")
        print("uploads %d x %d MiB (%d keyframes each)" % (args.uploads, args.mb, args.keyframes))
        print("rss_before_mb %.0f" % (baseline / 1024))
        print("rss_while_held_mb %.0f" % (held_peak / 1024))
        print("rss_after_mb %.0f" % (after / 1024))
        print("rss_peak_mb %.0f" % (peak / 1024))
        print("results %s" % sorted(set(codes)))
    finally:
        daemon.stop()
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
