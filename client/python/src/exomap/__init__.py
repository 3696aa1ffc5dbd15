"""Python client of exomapd (docs/api.md, "Python client").

    from exomap import Client
    with Client("127.0.0.1:50051") as client:
        uploaded = client.upload_bundle("walk", progress=lambda sent, total: print(sent, total))
        client.wait_for_merge(uploaded.session.id)
        path = client.plan((0.0, 0.0), goal_label="office")

The generated messages and stubs are exomap.v1.*_pb2 and *_pb2_grpc, made from proto/ when
the package is built.
"""

from exomap.errors import ExomapError
from exomap.client import (Camera, Client, Localization, MergeProgress, PlannedPath, Pose,
                           QueryKeyframe, Session, UploadResult, Waypoint)

__all__ = ["Camera", "Client", "ExomapError", "Localization", "MergeProgress", "PlannedPath",
           "Pose", "QueryKeyframe", "Session", "UploadResult", "Waypoint"]
