"""Builds the exomap package; the gRPC stubs are generated here from the repository's protos.

build_py runs protoc (--python_out) with grpc's Python plugin (--grpc_python_out) on
proto/exomap/**/*.proto and writes exomap/v1/*_pb2.py and *_pb2_grpc.py straight into the
build directory, so that no generated file lives in the source tree (none can drift from the
protos). The protos are found at ../../proto relative to this file (the repository layout),
or in $EXOMAP_PROTO_DIR. protoc and grpc_python_plugin are Debian's protobuf-compiler and
protobuf-compiler-grpc (deploy/install-deps.sh); $PROTOC and $GRPC_PYTHON_PLUGIN override
where they are.
"""

import glob
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))


def find_tool(env, name):
    path = os.environ.get(env) or shutil.which(name)
    if not path:
        raise SystemExit("exomap: %s not found; install protobuf-compiler and "
                         "protobuf-compiler-grpc (deploy/install-deps.sh) or set %s" % (name, env))
    return path


def generate_stubs(out_dir):
    proto_dir = os.environ.get("EXOMAP_PROTO_DIR") or os.path.join(HERE, "..", "..", "proto")
    protos = sorted(glob.glob(os.path.join(proto_dir, "exomap", "**", "*.proto"), recursive=True))
    if not protos:
        raise SystemExit("exomap: no exomap/**/*.proto under %s; build from the repository "
                         "checkout (pip install ./client/python) or set EXOMAP_PROTO_DIR"
                         % os.path.abspath(proto_dir))
    command = [find_tool("PROTOC", "protoc"), "--proto_path=" + proto_dir,
               "--python_out=" + out_dir, "--grpc_python_out=" + out_dir,
               "--plugin=protoc-gen-grpc_python=" +
               find_tool("GRPC_PYTHON_PLUGIN", "grpc_python_plugin")] + protos
    subprocess.run(command, check=True)
    for package in {os.path.dirname(os.path.relpath(p, proto_dir)) for p in protos}:
        # exomap/ itself is the hand-written package; its subpackages (exomap/v1) are made here.
        if package != "exomap":
            open(os.path.join(out_dir, package, "__init__.py"), "a").close()


class BuildPyWithStubs(build_py):
    def run(self):
        super().run()
        if not self.dry_run:
            generate_stubs(self.build_lib)


setup(cmdclass={"build_py": BuildPyWithStubs})
