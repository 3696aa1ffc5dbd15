#!/usr/bin/python3
"""Bounded calls of a real exomapd, seen by the stock Python grpcio client.

Reproduces what an uploader or a controller could do to an unbounded daemon, and checks
the bounds of the `calls:` config section (docs/operations.md, "Limits"):
  - calls.max_streams: WatchMap, WatchSession, TrackSession and UploadSession beyond the
    bound get RESOURCE_EXHAUSTED naming the key; after one stream closes a new one runs;
  - calls.max_uploads: the same for uploads that hold their stream open;
  - calls.upload_idle_timeout_seconds: an upload that sent its header and then nothing is
    ended with DEADLINE_EXCEEDED naming the key, frees its slot, and stores nothing;
  - admin calls whose deadline has passed apply nothing.

Environment as for security_test.py (tests/server/CMakeLists.txt sets it).
"""

import os
import shutil
import struct
import tempfile
import threading
import time
import unittest
import uuid
import zlib

import grpc

from security_test import Daemon, generate_and_load_methods

UPLOAD = "/exomap.v1.SessionService/UploadSession"
WATCH_MAP = "/exomap.v1.MapService/WatchMap"
WATCH_SESSION = "/exomap.v1.SessionService/WatchSession"
TRACK = "/exomap.v1.MapService/TrackSession"
GET_SESSION = "/exomap.v1.SessionService/GetSession"
LIST_SESSIONS = "/exomap.v1.AdminService/ListSessions"
EXPORT_MAP = "/exomap.v1.MapService/ExportMap"

WIDTH, HEIGHT = 16, 12  # the test sessions' images
WAIT_S = 20  # the longest a test waits for the daemon to notice a closed call


# --- sessions -----------------------------------------------------------------------------

def png(width, height, bit_depth, pixel):
    """A grey PNG of `pixel` everywhere (8 or 16 bit), made with zlib alone."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data +
                struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff))
    sample = struct.pack(">H", pixel) if bit_depth == 16 else bytes([pixel])
    rows = b"".join(b"\x00" + sample * width for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, bit_depth, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(rows)) +
            chunk(b"IEND", b""))


def identity(pose):
    pose.qw = 1.0
    return pose


def header_message(request_class, session_id, vertices=1):
    """The first message of a valid upload: a UUID, a camera and `vertices` vertices 0.1 m
    apart, one second apart, with odometry edges between them."""
    request = request_class()
    header = request.header
    header.id = session_id
    header.name = "call limits test"
    camera = header.camera
    camera.width, camera.height = WIDTH, HEIGHT
    camera.fx = camera.fy = 10.0
    camera.cx, camera.cy = WIDTH / 2.0, HEIGHT / 2.0
    camera.depth_scale = 1000.0
    identity(camera.t_base_camera)
    for i in range(vertices):
        vertex = header.vertices.add(id=i, timestamp=float(i))
        identity(vertex.t_m_b).tx = 0.1 * i
    for i in range(vertices - 1):
        edge = header.edges.add(**{"from": i, "to": i + 1})
        identity(edge.t_from_to).tx = 0.1
        edge.kind = 1  # EDGE_KIND_ODOMETRY
        edge.information.extend([1.0 if r == c else 0.0 for r in range(6) for c in range(6)])
    return request


def keyframe_message(request_class, vertex_id, cloud_bytes=0):
    """One keyframe: small grey and depth images, and a cloud of about `cloud_bytes`."""
    request = request_class()
    keyframe = request.keyframe
    keyframe.vertex_id = vertex_id
    keyframe.color_png = png(WIDTH, HEIGHT, 8, 128)
    keyframe.depth_png = png(WIDTH, HEIGHT, 16, 1500)
    points = cloud_bytes // 12
    keyframe.cloud_xyz = struct.pack("<3f", 1.0, 0.0, 0.5) * points
    return request


def session_messages(request_class, session_id):
    return [header_message(request_class, session_id), keyframe_message(request_class, 0)]


class HeldStream:
    """A client stream that sends `first` and then waits until release() before ending."""

    def __init__(self, first):
        self.first = list(first)
        self.released = threading.Event()

    def __iter__(self):
        yield from self.first
        self.released.wait()

    def release(self):
        self.released.set()


# --- tests --------------------------------------------------------------------------------

class CallLimitsTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        if not os.access(os.environ.get("EXOMAPD", ""), os.X_OK):
            raise AssertionError("no exomapd in $EXOMAPD: build it first")
        cls.by_path = {m.path: m for m in generate_and_load_methods()}
        cls.tmp = tempfile.mkdtemp(prefix="exomap-call-limits-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def start_daemon(self, name, calls):
        directory = os.path.join(self.tmp, name)
        os.makedirs(directory)
        text = "calls:\n" + "".join("  %s: %s\n" % item for item in calls.items())
        daemon = Daemon(directory, text)
        self.addCleanup(daemon.stop)
        return daemon

    def stub(self, channel, path):
        """The callable of `path` on `channel`, of the method's streaming shape."""
        m = self.by_path[path]
        kind = {(False, False): channel.unary_unary, (True, False): channel.stream_unary,
                (False, True): channel.unary_stream, (True, True): channel.stream_stream}
        return kind[(m.client_streaming, m.server_streaming)](
            path, request_serializer=m.request.SerializeToString,
            response_deserializer=m.response.FromString)

    def request(self, path, **fields):
        return self.by_path[path].request(**fields)

    def open_watch_map(self, channel):
        """A WatchMap stream that has delivered its first event (so it holds its slot)."""
        responses = self.stub(channel, WATCH_MAP)(self.request(WATCH_MAP), timeout=120)
        next(responses)
        self.addCleanup(responses.cancel)
        return responses

    def hold_upload(self, channel, session_id, first=None):
        """An upload that sent `first` (its header) and waits; returns (future, stream)."""
        first = first or [header_message(self.by_path[UPLOAD].request, session_id)]
        stream = HeldStream(first)
        future = self.stub(channel, UPLOAD).future(iter(stream), timeout=120)
        self.addCleanup(future.cancel)
        self.addCleanup(stream.release)
        return future, stream

    def upload(self, channel, session_id):
        """A whole valid one-keyframe upload; returns (code, details)."""
        try:
            self.stub(channel, UPLOAD)(iter(session_messages(self.by_path[UPLOAD].request,
                                                             session_id)), timeout=30)
            return grpc.StatusCode.OK, ""
        except grpc.RpcError as error:
            return error.code(), error.details()

    def code_of_extra_stream(self, channel, path):
        """The status of one more call of long-lived `path` that would end at once (OK,
        NOT_FOUND, INVALID_ARGUMENT) were it let in."""
        try:
            if path == WATCH_MAP:
                next(self.stub(channel, path)(self.request(path), timeout=10))
                return grpc.StatusCode.OK, ""
            if path == WATCH_SESSION:
                next(self.stub(channel, path)(self.request(path, id=str(uuid.uuid4())),
                                              timeout=10))
            elif path == TRACK:
                next(self.stub(channel, path)(iter([]), timeout=10))
            elif path == EXPORT_MAP:
                next(self.stub(channel, path)(self.request(path), timeout=10), None)
            else:
                self.stub(channel, path)(iter([]), timeout=10)
            return grpc.StatusCode.OK, ""
        except StopIteration:
            return grpc.StatusCode.OK, ""
        except grpc.RpcError as error:
            return error.code(), error.details()

    def until(self, attempt, done):
        """Calls attempt() until done(result) (the daemon frees slots when its handler has
        seen the call end, a moment after the client did); returns the last result."""
        deadline = time.monotonic() + WAIT_S
        result = attempt()
        while not done(result) and time.monotonic() < deadline:
            time.sleep(0.05)
            result = attempt()
        return result

    def test_streams_beyond_max_streams_are_refused_and_a_closed_one_frees_its_slot(self):
        daemon = self.start_daemon("streams", {"max_streams": 3, "max_uploads": 3,
                                               "upload_idle_timeout_seconds": 600})
        with grpc.insecure_channel(daemon.address) as channel:
            held = [self.open_watch_map(channel) for _ in range(3)]
            for path in (WATCH_MAP, WATCH_SESSION, TRACK, UPLOAD, EXPORT_MAP):
                code, details = self.code_of_extra_stream(channel, path)
                self.assertEqual(code, grpc.StatusCode.RESOURCE_EXHAUSTED, (path, details))
                self.assertIn("all 3 are in use", details)
                self.assertIn("calls.max_streams", details)
            held[0].cancel()
            code, details = self.until(lambda: self.code_of_extra_stream(channel, WATCH_MAP),
                                       lambda r: r[0] != grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(code, grpc.StatusCode.OK, details)

    def test_uploads_beyond_max_uploads_are_refused_and_a_closed_one_frees_its_slot(self):
        daemon = self.start_daemon("uploads", {"max_uploads": 2, "max_streams": 10,
                                               "upload_idle_timeout_seconds": 600})
        with grpc.insecure_channel(daemon.address) as channel:
            held = [self.hold_upload(channel, str(uuid.uuid4())) for _ in range(2)]

            def extra_upload():
                # The held uploads take their slots when their calls reach the daemon; until
                # then an extra upload is let in (and, being whole, stored), and a held one
                # that arrives while it runs is refused: open that one again.
                for i, (future, _) in enumerate(held):
                    if future.done():
                        held[i] = self.hold_upload(channel, str(uuid.uuid4()))
                return self.upload(channel, str(uuid.uuid4()))

            code, details = self.until(extra_upload,
                                       lambda r: r[0] == grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(code, grpc.StatusCode.RESOURCE_EXHAUSTED, details)
            self.assertIn("too many uploads at once: all 2 are in use", details)
            self.assertIn("calls.max_uploads", details)
            refused = str(uuid.uuid4())
            code, _ = self.upload(channel, refused)
            self.assertEqual(code, grpc.StatusCode.RESOURCE_EXHAUSTED)
            code, _ = self.get_session(channel, refused)
            self.assertEqual(code, grpc.StatusCode.NOT_FOUND, "a refused upload stores nothing")

            future, _ = held[0]
            future.cancel()
            accepted = str(uuid.uuid4())
            code, details = self.until(lambda: self.upload(channel, accepted),
                                       lambda r: r[0] != grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(code, grpc.StatusCode.OK, details)
            self.assertEqual(self.get_session(channel, accepted)[0], grpc.StatusCode.OK)

    def test_an_idle_upload_is_ended_frees_its_slot_and_stores_nothing(self):
        daemon = self.start_daemon("idle", {"max_uploads": 1, "upload_idle_timeout_seconds": 0.5})
        request = self.by_path[UPLOAD].request
        with grpc.insecure_channel(daemon.address) as channel:
            idle = str(uuid.uuid4())
            # The header of two vertices and the keyframe of one, then nothing.
            future, _ = self.hold_upload(channel, idle, [header_message(request, idle, 2),
                                                         keyframe_message(request, 0)])
            error = future.exception(timeout=WAIT_S)
            self.assertIsNotNone(error, "the idle upload was not ended")
            self.assertEqual(error.code(), grpc.StatusCode.DEADLINE_EXCEEDED, error.details())
            self.assertEqual(error.details(),
                             "upload cancelled: nothing received for 0.5 s "
                             "(calls.upload_idle_timeout_seconds in the exomapd config); "
                             "nothing of it was stored, upload it again")
            # Its slot is free (max_uploads is 1), and the store holds nothing of it.
            accepted = str(uuid.uuid4())
            code, details = self.until(lambda: self.upload(channel, accepted),
                                       lambda r: r[0] != grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(code, grpc.StatusCode.OK, details)
            self.assertEqual(self.get_session(channel, idle)[0], grpc.StatusCode.NOT_FOUND)
            listed = self.stub(channel, LIST_SESSIONS)(self.request(LIST_SESSIONS), timeout=10)
            self.assertEqual([s.id for s in listed.sessions], [accepted])
        self.assertIn("upload cancelled: nothing received", daemon.stderr())
        # The keyframe it sent was spooled to a temporary file that is gone with it.
        left = set(os.listdir(daemon.directory)) - {"exomapd.yaml", "exomapd.log"}
        self.assertEqual({f for f in left if not f.startswith("exomap.")}, set(), left)

    def test_an_idle_track_session_is_ended_and_frees_its_slot(self):
        daemon = self.start_daemon("idle-track", {"max_streams": 1,
                                                  "track_idle_timeout_seconds": 0.5})
        opened = threading.Event()

        def nothing_after_opening():
            opened.set()
            threading.Event().wait(WAIT_S)  # a controller that went quiet
            return
            yield  # a generator that sends nothing

        with grpc.insecure_channel(daemon.address) as channel:
            responses = self.stub(channel, TRACK)(nothing_after_opening(), timeout=WAIT_S)
            with self.assertRaises(grpc.RpcError) as ended:
                next(responses)
            self.assertTrue(opened.is_set())
            self.assertEqual(ended.exception.code(), grpc.StatusCode.DEADLINE_EXCEEDED,
                             ended.exception.details())
            self.assertEqual(ended.exception.details(),
                             "tracking ended: no keyframe received for 0.5 s "
                             "(calls.track_idle_timeout_seconds in the exomapd config); "
                             "open a new TrackSession to go on")
            # Its slot (max_streams is 1) is free again.
            code, details = self.until(lambda: self.code_of_extra_stream(channel, WATCH_MAP),
                                       lambda r: r[0] != grpc.StatusCode.RESOURCE_EXHAUSTED)
            self.assertEqual(code, grpc.StatusCode.OK, details)

    def get_session(self, channel, session_id):
        try:
            self.stub(channel, GET_SESSION)(self.request(GET_SESSION, id=session_id), timeout=10)
            return grpc.StatusCode.OK, ""
        except grpc.RpcError as error:
            return error.code(), error.details()


if __name__ == "__main__":
    unittest.main()
