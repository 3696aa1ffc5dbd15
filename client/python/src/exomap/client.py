"""A small typed client of exomapd over the generated gRPC stubs (exomap.v1.*_pb2_grpc).

Every call raises ExomapError (gRPC code and the server's message) on failure; results are
plain dataclasses. Enum values are given as the CLI's JSON spells them: session states lower
case ("merged"), plan and localization statuses upper case ("OK", "LOCALIZED").
"""

import os
from dataclasses import dataclass, field
from typing import Callable, Iterator, List, Optional, Sequence, Tuple, Union

import grpc

from exomap import bundle
from exomap.errors import ExomapError
from exomap.v1 import (admin_service_pb2, admin_service_pb2_grpc, localization_pb2,
                       map_service_pb2_grpc, navigation_pb2, session_pb2,
                       session_service_pb2, session_service_pb2_grpc)

CALL_TIMEOUT_S = 30.0
UPLOAD_TIMEOUT_S = 1800.0
WATCH_TIMEOUT_S = 3600.0
MAX_MESSAGE_BYTES = 64 << 20  # as the C++ client's ClientOptions


def _enum_name(enum, value: int, prefix: str) -> str:
    return enum.Name(value)[len(prefix):]


@dataclass(frozen=True)
class Pose:
    """A rigid transform: translation in metres, unit quaternion (x, y, z, w)."""
    tx: float = 0.0
    ty: float = 0.0
    tz: float = 0.0
    qx: float = 0.0
    qy: float = 0.0
    qz: float = 0.0
    qw: float = 1.0

    @staticmethod
    def from_proto(p: session_pb2.Pose) -> "Pose":
        return Pose(p.tx, p.ty, p.tz, p.qx, p.qy, p.qz, p.qw)

    def to_proto(self) -> session_pb2.Pose:
        return session_pb2.Pose(tx=self.tx, ty=self.ty, tz=self.tz, qx=self.qx, qy=self.qy,
                                qz=self.qz, qw=self.qw)


@dataclass(frozen=True)
class Camera:
    """A pinhole RGB-D camera and its mount on the base frame (session.yaml's camera)."""
    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    depth_scale: float
    t_base_camera: Pose
    stereo_baseline: float = 0.0

    @staticmethod
    def from_session_yaml(path: str) -> "Camera":
        """The camera of a session.yaml file, e.g. a bundle's."""
        c = bundle.read_camera(path)
        return Camera(c.width, c.height, c.fx, c.fy, c.cx, c.cy, c.depth_scale,
                      Pose.from_proto(c.t_base_camera), c.stereo_baseline)

    def to_proto(self) -> session_pb2.CameraCalibration:
        return session_pb2.CameraCalibration(
            width=self.width, height=self.height, fx=self.fx, fy=self.fy, cx=self.cx,
            cy=self.cy, depth_scale=self.depth_scale, t_base_camera=self.t_base_camera.to_proto(),
            stereo_baseline=self.stereo_baseline)


@dataclass(frozen=True)
class Session:
    """A stored session without its heavy data (SessionSummary)."""
    id: str
    name: str
    device: str
    started_at_ms: int
    uploaded_at_ms: int
    state: str  # "received", "merging", "merged", "rejected", "rolled_back", "disconnected"
    reason: str
    vertex_count: int
    edge_count: int
    keyframe_count: int
    blob_bytes: int
    content_digest: str
    upload_seq: int

    @staticmethod
    def from_proto(s: session_pb2.SessionSummary) -> "Session":
        return Session(s.id, s.name, s.device, s.started_at_ms, s.uploaded_at_ms,
                       _enum_name(session_pb2.SessionState, s.state, "SESSION_STATE_").lower(),
                       s.reason, s.vertex_count, s.edge_count, s.keyframe_count, s.blob_bytes,
                       s.content_digest, s.upload_seq)


@dataclass(frozen=True)
class UploadResult:
    session: Session
    already_stored: bool  # this exact session had been stored before (a retried upload)


@dataclass(frozen=True)
class MergeProgress:
    """Where a session's merge stands; `done` on the last one."""
    session_id: str
    stage: str  # "queued", "features", "loops", "registration", "optimisation", "change",
    #             "commit" or "done" (MergeStage without its prefix, lower case)
    fraction: float
    state: str  # as Session.state
    reason: str
    keyframes_done: int
    candidates: int
    inter_session_edges: int
    map_version: int
    done: bool

    @staticmethod
    def from_proto(m: session_service_pb2.MergeProgress) -> "MergeProgress":
        return MergeProgress(
            m.session_id,
            _enum_name(session_service_pb2.MergeStage, m.merge_stage, "MERGE_STAGE_").lower(),
            m.fraction,
            _enum_name(session_pb2.SessionState, m.state, "SESSION_STATE_").lower(), m.reason,
            m.keyframes_done, m.candidates, m.inter_session_edges, m.map_version, m.done)


@dataclass(frozen=True)
class Waypoint:
    x: float
    y: float
    z: float  # ground elevation, metres
    yaw: float  # radians, counter-clockwise from +x, towards the next waypoint


@dataclass(frozen=True)
class PlannedPath:
    """PlanPath's answer: status "OK" with waypoints, or why there is no path."""
    status: str  # "OK", "START_NOT_TRAVERSABLE", "GOAL_NOT_TRAVERSABLE", "DISCONNECTED", ...
    message: str
    waypoints: List[Waypoint]
    length: float  # along the floor (x-y), metres
    version: int
    places: List[str]
    goal: Optional[Tuple[float, float]]  # the goal actually planned to


@dataclass(frozen=True)
class QueryKeyframe:
    """One keyframe as the exoskeleton sees it now (localize)."""
    color_png: bytes
    depth_png: bytes = b""
    t_odom_base: Optional[Pose] = None  # required when several keyframes are sent
    timestamp: float = 0.0


@dataclass(frozen=True)
class Localization:
    """Localize's answer: status "LOCALIZED" with pose, or "NOT_LOCALIZED" and why."""
    status: str
    failure: str  # "NONE", "NO_PLACE_CANDIDATE", "TOO_FEW_INLIERS", "AMBIGUOUS"
    reason: str
    version: int
    pose: Pose  # T_map_base of the newest keyframe
    covariance: List[float]  # 36 values, row-major, (x, y, z, rx, ry, rz)
    t_map_odom: Pose
    session_id: str
    inliers: int
    candidates: int
    matches: List[Tuple[int, str, int, int]] = field(default_factory=list)
    # (query index, session id, vertex id, inliers), most inliers first


Progress = Callable[[int, int], None]


class Client:
    """A connection to exomapd at "host:port": plaintext, or TLS when tls_ca (a PEM file of
    the CA that signed exomapd's certificate) is given; `token` is sent as a bearer token on
    every call. Connecting is lazy: the first call reports a daemon that is not there."""

    def __init__(self, address: str, token: Optional[str] = None, tls_ca: Optional[str] = None):
        options = [("grpc.max_send_message_length", MAX_MESSAGE_BYTES),
                   ("grpc.max_receive_message_length", MAX_MESSAGE_BYTES)]
        if tls_ca is not None:
            try:
                with open(tls_ca, "rb") as f:
                    credentials = grpc.ssl_channel_credentials(root_certificates=f.read())
            except OSError as error:
                raise ExomapError.local_error("%s: %s" % (tls_ca, error.strerror)) from None
            self._channel = grpc.secure_channel(address, credentials, options)
        else:
            self._channel = grpc.insecure_channel(address, options)
        self._metadata = [("authorization", "Bearer " + token)] if token else None
        self._sessions = session_service_pb2_grpc.SessionServiceStub(self._channel)
        self._admin = admin_service_pb2_grpc.AdminServiceStub(self._channel)
        self._maps = map_service_pb2_grpc.MapServiceStub(self._channel)

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _unary(self, method, request, timeout: float = CALL_TIMEOUT_S):
        try:
            return method(request, timeout=timeout, metadata=self._metadata)
        except grpc.RpcError as error:
            raise ExomapError.from_rpc(error) from None

    def upload_bundle(self, directory: str, progress: Optional[Progress] = None) -> UploadResult:
        """Uploads the bundle in `directory` as `exomap upload` does: the header is read and
        checked before anything is sent, then one keyframe at a time is read and streamed.
        `progress(sent, total)` is called after each keyframe is handed to gRPC (from
        gRPC's sending thread; what it raises cancels the upload and is raised here). A bad
        keyframe file cancels the upload (nothing is stored) and raises the local error
        naming the file."""
        directory = os.fspath(directory)
        header = bundle.open_bundle(directory)
        # gRPC runs this generator on its own thread and, when it raises, only cancels the
        # call: the exception (a bad keyframe file, or one from `progress`) is kept here.
        raised: List[BaseException] = []

        def requests() -> Iterator[session_service_pb2.UploadSessionRequest]:
            try:
                yield session_service_pb2.UploadSessionRequest(header=header)
                total = len(header.vertices)
                for i, vertex in enumerate(header.vertices):
                    keyframe = bundle.read_keyframe(directory, vertex.id)
                    yield session_service_pb2.UploadSessionRequest(keyframe=keyframe)
                    if progress:
                        progress(i + 1, total)
            except Exception as error:
                raised.append(error)
                raise

        try:
            response = self._sessions.UploadSession(requests(), timeout=UPLOAD_TIMEOUT_S,
                                                    metadata=self._metadata)
        except grpc.RpcError as error:
            if raised:
                raise raised[0] from None
            raise ExomapError.from_rpc(error) from None
        return UploadResult(Session.from_proto(response.session), response.already_stored)

    def get_session(self, session_id: str) -> Session:
        response = self._unary(self._sessions.GetSession,
                               session_service_pb2.GetSessionRequest(id=session_id))
        return Session.from_proto(response.session)

    def list_sessions(self) -> List[Session]:
        """Every stored session in upload order (all pages; needs the admin role)."""
        sessions: List[Session] = []
        request = admin_service_pb2.ListSessionsRequest(page_size=1000)
        while True:
            response = self._unary(self._admin.ListSessions, request)
            sessions += [Session.from_proto(s) for s in response.sessions]
            if not response.next_page_token:
                return sessions
            request.page_token = response.next_page_token

    def watch_session(self, session_id: str,
                      timeout: float = WATCH_TIMEOUT_S) -> Iterator[MergeProgress]:
        """The progress of a session's merge, one update per stage change or step, ending
        with the update whose `done` is set (merged, disconnected or rejected)."""
        stream = self._sessions.WatchSession(
            session_service_pb2.WatchSessionRequest(id=session_id), timeout=timeout,
            metadata=self._metadata)
        try:
            for message in stream:
                yield MergeProgress.from_proto(message)
        except grpc.RpcError as error:
            raise ExomapError.from_rpc(error) from None
        finally:
            stream.cancel()

    def wait_for_merge(self, session_id: str, timeout: float = WATCH_TIMEOUT_S) -> MergeProgress:
        """Follows watch_session to its end; returns the last update (state says how)."""
        last = None
        for last in self.watch_session(session_id, timeout):
            pass
        if last is None or not last.done:
            raise ExomapError(grpc.StatusCode.UNAVAILABLE,
                              "the watch of session %s ended before its merge did" % session_id)
        return last

    def plan(self, start: Tuple[float, float], goal_label: Optional[str] = None,
             goal: Optional[Tuple[float, float]] = None,
             timeout: float = CALL_TIMEOUT_S) -> PlannedPath:
        """Plans a path on the head map version from `start` (x, y in the map frame) to a
        place label or to a point: exactly one of goal_label and goal."""
        if (goal_label is None) == (goal is None):
            raise ExomapError.local_error("plan needs exactly one of goal_label and goal")
        request = navigation_pb2.PlanPathRequest(start=navigation_pb2.Point2(x=start[0],
                                                                            y=start[1]))
        if goal_label is not None:
            request.goal_label = goal_label
        else:
            request.goal_point.x, request.goal_point.y = goal
        r = self._unary(self._maps.PlanPath, request, timeout)
        return PlannedPath(
            _enum_name(navigation_pb2.PlanStatus, r.status, "PLAN_STATUS_"), r.message,
            [Waypoint(w.x, w.y, w.z, w.yaw) for w in r.waypoints], r.length, r.version,
            list(r.places), (r.goal.x, r.goal.y) if r.HasField("goal") else None)

    def localize(self, keyframes: Sequence[Union[bytes, QueryKeyframe]],
                 camera: Camera, timeout: float = CALL_TIMEOUT_S) -> Localization:
        """Finds the exoskeleton in the head map from 1-32 keyframes (a colour PNG's bytes,
        or a QueryKeyframe), oldest first, seen by `camera`; never modifies the map."""
        request = localization_pb2.LocalizeRequest(camera=camera.to_proto())
        for keyframe in keyframes:
            if isinstance(keyframe, (bytes, bytearray)):
                keyframe = QueryKeyframe(bytes(keyframe))
            query = request.keyframes.add(color_image=keyframe.color_png,
                                          depth_image=keyframe.depth_png,
                                          timestamp=keyframe.timestamp)
            if keyframe.t_odom_base is not None:
                query.t_odom_base.CopyFrom(keyframe.t_odom_base.to_proto())
        r = self._unary(self._maps.Localize, request, timeout)
        return Localization(
            _enum_name(localization_pb2.LocalizationStatus, r.status, "LOCALIZATION_STATUS_"),
            _enum_name(localization_pb2.LocalizationFailure, r.failure, "LOCALIZATION_FAILURE_"),
            r.reason, r.version, Pose.from_proto(r.pose), list(r.covariance),
            Pose.from_proto(r.t_map_odom), r.session_id, r.inliers, r.candidates,
            [(m.query_index, m.session_id, m.vertex_id, m.inliers) for m in r.matches])
