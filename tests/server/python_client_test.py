#!/usr/bin/python3
"""The Python client (client/python) against a real exomapd, next to the C++ CLI.

pip-installs client/python into a temporary venv (--system-site-packages for Debian's grpcio,
protobuf and PyYAML; --no-build-isolation --no-index, so offline) rather than putting the
source on PYTHONPATH: the stubs exist only once the package is built (setup.py generates them
from proto/), so this is the install a user does, stub generation included. Then, on one
exomapd on a loopback port with a temporary store:
  - simulates the planning demo (seed 1), uploads walk s1 with a progress callback, follows
    its merge to `merged`, and lists it;
  - `exomap upload` of the same folder finds it already stored: both clients send the same
    content;
  - plans from the demo's start to the label "office" and gets the path `exomap plan --json`
    gives on the same daemon (waypoints and length within 1 mm);
  - localizes one of the walk's keyframes in the map;
  - a missing bundle folder is an error naming it, found before any call; a missing
    keyframe file cancels the upload midway, names the file and stores nothing.

Environment (tests/server/CMakeLists.txt): EXOMAPD, EXOMAP_CLI, EXOMAP_SIM,
EXOMAP_PY_CLIENT_DIR (client/python). Exits 77 (skipped) only when
Debian's python3-grpcio is not installed.
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

try:
    import grpc  # noqa: F401  (the client needs it; the venv sees Debian's)
except ImportError:
    print("python_client_test.py: SKIPPED: python3-grpcio is not installed "
          "(deploy/install-deps.sh installs it)")
    sys.exit(77)

from security_test import Daemon  # noqa: E402  (the exomapd helper of the TLS test)

EXOMAPD = os.environ.get("EXOMAPD", "")
EXOMAP_CLI = os.environ.get("EXOMAP_CLI", "")
EXOMAP_SIM = os.environ.get("EXOMAP_SIM", "")
CLIENT_DIR = os.environ.get("EXOMAP_PY_CLIENT_DIR", "")
MM = 1e-3


def install_client(venv):
    """Makes a venv seeing the system's packages, pip-installs client/python into it offline
    and returns its site-packages folder."""
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", venv], check=True)
    python = os.path.join(venv, "bin", "python")
    install = subprocess.run([python, "-m", "pip", "install", "--no-build-isolation",
                              "--no-index", "--disable-pip-version-check", CLIENT_DIR],
                             capture_output=True, text=True, timeout=300)
    if install.returncode != 0:
        raise AssertionError("pip install of %s failed:\n%s%s"
                             % (CLIENT_DIR, install.stdout, install.stderr))
    return subprocess.run([python, "-c", "import sysconfig; print(sysconfig.get_paths()"
                           "['purelib'])"], check=True, capture_output=True,
                          text=True).stdout.strip()


class PythonClientTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        for name, value in (("EXOMAPD", EXOMAPD), ("EXOMAP_CLI", EXOMAP_CLI),
                            ("EXOMAP_SIM", EXOMAP_SIM), ("EXOMAP_PY_CLIENT_DIR", CLIENT_DIR)):
            if not value:
                raise AssertionError("environment variable %s is not set" % name)
        cls.tmp = tempfile.mkdtemp(prefix="exomap-pyclient-")
        try:
            site_packages = install_client(os.path.join(cls.tmp, "venv"))
            sys.path.insert(0, site_packages)
            import exomap
            cls.exomap = exomap
            cls.demo = os.path.join(cls.tmp, "demo")
            subprocess.run([EXOMAP_SIM, "scenario", "planning-demo", "--seed", "1", "--out",
                            cls.demo], check=True, stdout=subprocess.DEVNULL, timeout=600)
            with open(os.path.join(cls.demo, "scenario.json")) as f:
                cls.scenario = json.load(f)
            daemon_dir = os.path.join(cls.tmp, "daemon")
            os.makedirs(daemon_dir)
            cls.daemon = Daemon(daemon_dir, "")
        except BaseException:
            shutil.rmtree(cls.tmp, ignore_errors=True)
            raise
        cls.client = exomap.Client(cls.daemon.address)

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        cls.daemon.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def cli(self, *args):
        result = subprocess.run([EXOMAP_CLI, "--server", self.daemon.address] + list(args),
                                capture_output=True, text=True, timeout=600)
        self.assertEqual(result.returncode, 0, result.stderr)
        return json.loads(result.stdout)

    def test_1_the_installed_package_is_the_built_one(self):
        self.assertTrue(self.exomap.__file__.startswith(os.path.join(self.tmp, "venv")),
                        self.exomap.__file__)
        from exomap.v1 import map_service_pb2_grpc  # generated at install time
        self.assertTrue(hasattr(map_service_pb2_grpc, "MapServiceStub"))

    def test_2_upload_merge_plan_and_localize_as_the_cli_does(self):
        s1 = next(s for s in self.scenario["sessions"] if s["dir"] == "s1")
        walk = os.path.join(self.demo, "s1")
        calls = []
        uploaded = self.client.upload_bundle(walk, progress=lambda sent, total:
                                             calls.append((sent, total)))
        n = s1["vertices"]
        self.assertEqual(calls, [(i, n) for i in range(1, n + 1)])
        self.assertEqual(uploaded.session.id, s1["id"])
        self.assertEqual(uploaded.session.keyframe_count, n)
        self.assertFalse(uploaded.already_stored)

        updates = list(self.client.watch_session(s1["id"]))
        self.assertTrue(updates, "WatchSession sent nothing")
        self.assertEqual([u.done for u in updates], [False] * (len(updates) - 1) + [True])
        self.assertEqual(updates[-1].stage, "done")
        known = {"queued", "features", "loops", "registration", "optimisation", "change",
                 "commit", "done"}
        self.assertTrue({u.stage for u in updates} <= known, [u.stage for u in updates])
        self.assertEqual(updates[-1].state, "merged", updates[-1].reason)
        self.assertEqual(updates[-1].map_version, 1)

        listed = {s.id: s for s in self.client.list_sessions()}
        self.assertEqual(listed[s1["id"]].state, "merged")
        self.assertEqual(listed[s1["id"]].content_digest, uploaded.session.content_digest)

        # The C++ client reads the same folder into the same content: no ALREADY_EXISTS.
        again = self.cli("upload", walk, "--json")
        self.assertTrue(again["already_stored"], again)
        self.assertEqual(again["session"]["content_digest"], uploaded.session.content_digest)

        start = self.scenario["query"]["start"][:2]
        path = self.client.plan((start[0], start[1]), goal_label="office")
        expected = self.cli("plan", "--from", "%.17g,%.17g" % (start[0], start[1]),
                            "--to-label", "office", "--json")
        self.assertEqual(path.status, expected["status"])
        self.assertEqual(path.status, "OK", path.message)
        self.assertEqual(path.places, expected["places"])
        self.assertEqual(path.places[-1], "office")
        self.assertEqual(path.version, expected["version"])
        self.assertAlmostEqual(path.length, expected["length"], delta=MM)
        self.assertEqual(len(path.waypoints), len(expected["waypoints"]))
        for got, want in zip(path.waypoints, expected["waypoints"]):
            for axis in ("x", "y", "z"):
                self.assertAlmostEqual(getattr(got, axis), want[axis], delta=MM, msg=axis)
            self.assertAlmostEqual(got.yaw, want["yaw"], delta=1e-3)
        self.assertAlmostEqual(path.goal[0], expected["goal"]["x"], delta=MM)
        self.assertAlmostEqual(path.goal[1], expected["goal"]["y"], delta=MM)

        camera = self.exomap.Camera.from_session_yaml(os.path.join(walk, "session.yaml"))
        with open(os.path.join(walk, "keyframes", "10", "color.png"), "rb") as f:
            found = self.client.localize([f.read()], camera)
        self.assertEqual(found.status, "LOCALIZED", found.reason)
        self.assertEqual(found.session_id, s1["id"])

        with self.assertRaises(self.exomap.ExomapError) as unknown:
            self.client.plan((start[0], start[1]), goal_label="no_such_place")
        self.assertEqual(unknown.exception.code, grpc.StatusCode.NOT_FOUND)
        self.assertIn("office", unknown.exception.message)  # the known labels are listed

    def test_3_a_missing_bundle_folder_fails_before_any_call(self):
        # Nothing listens on this client's address: any RPC would fail UNAVAILABLE.
        nowhere = self.exomap.Client("127.0.0.1:1")
        missing = os.path.join(self.tmp, "no-such-walk")
        with self.assertRaises(self.exomap.ExomapError) as raised:
            nowhere.upload_bundle(missing)
        self.assertTrue(raised.exception.local)
        self.assertEqual(raised.exception.code, grpc.StatusCode.INVALID_ARGUMENT)
        self.assertEqual(raised.exception.message, missing + ": not a bundle directory")

        headerless = os.path.join(self.tmp, "headerless")
        os.makedirs(os.path.join(headerless, "keyframes"))
        with self.assertRaises(self.exomap.ExomapError) as raised:
            nowhere.upload_bundle(headerless)
        self.assertEqual(raised.exception.message, "session.yaml: missing")
        nowhere.close()

    def test_4_a_bad_keyframe_file_cancels_the_upload_and_names_the_file(self):
        broken = os.path.join(self.tmp, "broken-s1")
        shutil.copytree(os.path.join(self.demo, "s1"), broken)
        os.remove(os.path.join(broken, "keyframes", "5", "cloud.ply"))
        before = self.client.list_sessions()
        calls = []
        with self.assertRaises(self.exomap.ExomapError) as raised:
            self.client.upload_bundle(broken, progress=lambda sent, total: calls.append(sent))
        self.assertTrue(raised.exception.local)
        self.assertEqual(raised.exception.message, "keyframes/5/cloud.ply: missing")
        self.assertEqual(calls, [1, 2, 3, 4, 5])  # vertices 0-4 were sent
        self.assertEqual(self.client.list_sessions(), before)


if __name__ == "__main__":
    unittest.main()
