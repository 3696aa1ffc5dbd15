"""The one exception type of the exomap client."""

from typing import Optional

import grpc


class ExomapError(Exception):
    """A failed call: the gRPC status code and the server's message, or a local error found
    before anything was sent (local is True; e.g. a bundle file that is missing)."""

    def __init__(self, code: grpc.StatusCode, message: str, local: bool = False):
        super().__init__("%s: %s" % (code.name, message))
        self.code = code
        self.message = message
        self.local = local

    @classmethod
    def local_error(cls, message: str, code_name: str = "INVALID_ARGUMENT") -> "ExomapError":
        return cls(grpc.StatusCode[code_name], message, local=True)

    @classmethod
    def from_rpc(cls, error: grpc.RpcError) -> "ExomapError":
        code: Optional[grpc.StatusCode] = error.code() if hasattr(error, "code") else None
        details = error.details() if hasattr(error, "details") else str(error)
        return cls(code or grpc.StatusCode.UNKNOWN, details or "")
