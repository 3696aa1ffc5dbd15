#!/usr/bin/python3
"""TLS and roles of a real exomapd, seen by the stock Python grpcio client (issue 15).

Starts build/bin/exomapd on a loopback port with certificates made here by the openssl
command line and a tokens file with one token per role, then checks:
  - the roles matrix: every RPC of every exomap.v1 service x {no token, controller,
    uploader, admin, wrong token}, over TLS (allowed or denied as docs/api.md says) and as
    plaintext to the TLS port (never connects);
  - the audit log line of an admin Rollback (and of a denied one);
  - SIGHUP re-reads the tokens file: a new token works, a removed one fails, a bad file
    keeps the old tokens;
  - a non-loopback listen address without TLS and tokens is refused at start;
  - with --listen 127.0.0.1:0 the process listens on exactly one TCP port, the printed one;
  - client certificates (tls.client_ca) are required, and a cn: entry gives a role;
  - the exomap CLI (the C++ client library) with --tls-ca and --token / EXOMAP_TOKEN.

Environment (set by tests/server/CMakeLists.txt): EXOMAPD, EXOMAP_CLI, EXOMAP_PROTO_DIR,
EXOMAP_PY_GEN_DIR. Run with Debian's /usr/bin/python3 (python3-grpcio, python3-protobuf).
"""

import glob
import hashlib
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

try:
    import grpc
    from google.protobuf import descriptor_pb2, symbol_database
except ImportError as error:  # never a silent pass: the test fails and says what to install
    sys.exit("security_test.py: %s; install python3-grpcio and python3-protobuf "
             "(deploy/install-deps.sh) and run with /usr/bin/python3" % error)

EXOMAPD = os.environ.get("EXOMAPD", "")
EXOMAP_CLI = os.environ.get("EXOMAP_CLI", "")
PROTO_DIR = os.environ.get("EXOMAP_PROTO_DIR", "")
GEN_DIR = os.environ.get("EXOMAP_PY_GEN_DIR", "")

TOKENS = {"controller": "ctl-token-1", "uploader": "upl-token-1", "admin": "adm-token-1"}
WRONG_TOKEN = "not-a-token"
DENIED = (grpc.StatusCode.UNAUTHENTICATED, grpc.StatusCode.PERMISSION_DENIED)

# The roles table of docs/api.md: the role each RPC needs (admin may call everything).
NEEDED_ROLE = {
    "/exomap.v1.MapService/PlanPath": "controller",
    "/exomap.v1.MapService/WatchMap": "controller",
    "/exomap.v1.MapService/GetElevationMap": "controller",
    "/exomap.v1.MapService/GetTrajectory": "controller",
    "/exomap.v1.MapService/Localize": "controller",
    "/exomap.v1.MapService/TrackSession": "controller",
    "/exomap.v1.MapService/GetChanges": "controller",
    "/exomap.v1.MapService/ExportMap": "controller",
    "/exomap.v1.SessionService/UploadSession": "uploader",
    "/exomap.v1.SessionService/GetSession": "uploader",
    "/exomap.v1.SessionService/WatchSession": "uploader",
    "/exomap.v1.AdminService/ListSessions": "admin",
    "/exomap.v1.AdminService/DeleteSession": "admin",
    "/exomap.v1.AdminService/ListVersions": "admin",
    "/exomap.v1.AdminService/Rollback": "admin",
    "/exomap.v1.AdminService/RemergeSession": "admin",
    "/exomap.v1.AdminService/RetrainVocabulary": "admin",
}


def sha256_hex(text):
    return hashlib.sha256(text.encode()).hexdigest()


def tokens_file_text(tokens, extra=""):
    lines = ["# role name sha256(token)"]
    for role, token in tokens.items():
        lines.append("%s %s-holder %s" % (role, role, sha256_hex(token)))
    return "\n".join(lines) + "\n" + extra


# --- generated messages -------------------------------------------------------------------

class Method:
    """One RPC: its full path, streaming shape and message classes."""

    def __init__(self, path, request, response, client_streaming, server_streaming):
        self.path = path
        self.request = request
        self.response = response
        self.client_streaming = client_streaming
        self.server_streaming = server_streaming


def generate_and_load_methods():
    """protoc --python_out of proto/exomap into GEN_DIR; every method of every service."""
    os.makedirs(GEN_DIR, exist_ok=True)
    protos = sorted(glob.glob(os.path.join(PROTO_DIR, "exomap", "**", "*.proto"), recursive=True))
    subprocess.run(["protoc", "--proto_path=" + PROTO_DIR, "--python_out=" + GEN_DIR] + protos,
                   check=True)
    sys.path.insert(0, GEN_DIR)
    modules = []
    for proto in protos:
        name = os.path.relpath(proto, PROTO_DIR)[:-len(".proto")].replace("/", ".") + "_pb2"
        modules.append(__import__(name, fromlist=["DESCRIPTOR"]))
    db = symbol_database.Default()
    methods = []
    for module in modules:
        file_proto = descriptor_pb2.FileDescriptorProto()
        module.DESCRIPTOR.CopyToProto(file_proto)
        for service in file_proto.service:
            for m in service.method:
                methods.append(Method(
                    "/%s.%s/%s" % (file_proto.package, service.name, m.name),
                    db.GetSymbol(m.input_type.lstrip(".")), db.GetSymbol(m.output_type.lstrip(".")),
                    m.client_streaming, m.server_streaming))
    return methods


def call(channel, method, token=None, request=None, timeout=5.0):
    """Calls `method` with an empty (or the given) request; returns the status code. A
    stream that delivered a message counts as OK (it is then cancelled)."""
    metadata = [("authorization", "Bearer " + token)] if token is not None else None
    request = request if request is not None else method.request()
    serialize, deserialize = method.request.SerializeToString, method.response.FromString
    try:
        if not method.client_streaming and not method.server_streaming:
            channel.unary_unary(method.path, request_serializer=serialize,
                                response_deserializer=deserialize)(
                request, timeout=timeout, metadata=metadata)
            return grpc.StatusCode.OK
        if method.client_streaming and not method.server_streaming:
            channel.stream_unary(method.path, request_serializer=serialize,
                                 response_deserializer=deserialize)(
                iter([]), timeout=timeout, metadata=metadata)
            return grpc.StatusCode.OK
        if method.client_streaming:
            responses = channel.stream_stream(method.path, request_serializer=serialize,
                                              response_deserializer=deserialize)(
                iter([]), timeout=timeout, metadata=metadata)
        else:
            responses = channel.unary_stream(method.path, request_serializer=serialize,
                                             response_deserializer=deserialize)(
                request, timeout=timeout, metadata=metadata)
        try:
            next(responses)
            responses.cancel()
        except StopIteration:
            pass
        return grpc.StatusCode.OK
    except grpc.RpcError as error:
        return error.code()


def call_details(channel, method, token=None, request=None):
    """Like call(), but returns (code, message) of a unary call."""
    metadata = [("authorization", "Bearer " + token)] if token is not None else None
    try:
        channel.unary_unary(method.path, request_serializer=method.request.SerializeToString,
                            response_deserializer=method.response.FromString)(
            request if request is not None else method.request(), timeout=10, metadata=metadata)
        return grpc.StatusCode.OK, ""
    except grpc.RpcError as error:
        return error.code(), error.details()


# --- certificates and daemons -------------------------------------------------------------

def openssl(*args, cwd):
    subprocess.run(["openssl"] + list(args), cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)


def make_certificates(directory):
    """A CA, a server certificate for 127.0.0.1 and localhost, and a client certificate
    with CN recorder.lab, all signed by the CA."""
    key = ["-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"]
    openssl("req", "-x509", *key, "-keyout", "ca.key", "-out", "ca.pem", "-days", "2",
            "-subj", "/CN=exomap test CA", cwd=directory)
    for name, cn, ext in (
            ("server", "localhost",
             "subjectAltName=IP:127.0.0.1,DNS:localhost\nextendedKeyUsage=serverAuth\n"),
            ("client", "recorder.lab", "extendedKeyUsage=clientAuth\n")):
        with open(os.path.join(directory, name + ".ext"), "w") as f:
            f.write(ext)
        openssl("req", *key, "-keyout", name + ".key", "-out", name + ".csr", "-subj", "/CN=" + cn,
                cwd=directory)
        openssl("x509", "-req", "-in", name + ".csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                "-CAcreateserial", "-out", name + ".pem", "-days", "2", "-extfile", name + ".ext",
                cwd=directory)


def read_file(path):
    with open(path, "rb") as f:
        return f.read()


class Daemon:
    """One exomapd on 127.0.0.1:0 with a config file; stderr goes to `log`."""

    def __init__(self, directory, config_text, listen="127.0.0.1:0"):
        self.directory = directory
        self.config = os.path.join(directory, "exomapd.yaml")
        with open(self.config, "w") as f:
            f.write(config_text)
        self.log = os.path.join(directory, "exomapd.log")
        with open(self.log, "ab") as log:
            self.process = subprocess.Popen(
                [EXOMAPD, "--config", self.config, "--store", os.path.join(directory, "exomap.db"),
                 "--listen", listen],
                stdout=subprocess.PIPE, stderr=log)
        self.address = self._read_address()

    def _read_address(self):
        line = b""
        deadline = time.time() + 30
        while not line.endswith(b"\n") and time.time() < deadline:
            ready, _, _ = select.select([self.process.stdout], [], [], 0.2)
            if ready:
                chunk = os.read(self.process.stdout.fileno(), 256)
                if not chunk:
                    break
                line += chunk
        match = re.match(rb"listening on (\S+)\n", line)
        if not match:
            self.stop()
            raise AssertionError("exomapd did not start: %r\n%s" % (line, self.stderr()))
        return match.group(1).decode()

    def stderr(self):
        return read_file(self.log).decode(errors="replace")

    def stop(self):
        self.process.stdout.close()
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()


def listening_tcp_ports(pid):
    """The TCP ports process `pid` listens on, from /proc (no ss/netstat needed)."""
    inodes = set()
    for fd in os.listdir("/proc/%d/fd" % pid):
        try:
            target = os.readlink("/proc/%d/fd/%s" % (pid, fd))
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[len("socket:["):-1])
    ports = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            next(f)
            for row in f:
                fields = row.split()
                if fields[3] == "0A" and fields[9] in inodes:  # 0A: LISTEN
                    ports.append(int(fields[1].rsplit(":", 1)[1], 16))
    return ports


# --- tests --------------------------------------------------------------------------------

class SecurityTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        for name, value in (("EXOMAPD", EXOMAPD), ("EXOMAP_PROTO_DIR", PROTO_DIR),
                            ("EXOMAP_PY_GEN_DIR", GEN_DIR)):
            if not value:
                raise AssertionError("environment variable %s is not set" % name)
        if not os.access(EXOMAPD, os.X_OK):
            raise AssertionError("no exomapd at %s: build it first" % EXOMAPD)
        cls.methods = generate_and_load_methods()
        cls.by_path = {m.path: m for m in cls.methods}
        cls.tmp = tempfile.mkdtemp(prefix="exomap-security-")
        cls.certs = os.path.join(cls.tmp, "certs")
        os.makedirs(cls.certs)
        make_certificates(cls.certs)
        cls.tokens_file = os.path.join(cls.tmp, "tokens")
        with open(cls.tokens_file, "w") as f:
            f.write(tokens_file_text(TOKENS))
        cls.audit_log = os.path.join(cls.tmp, "audit.log")
        cls.daemon_dir = os.path.join(cls.tmp, "main")
        os.makedirs(cls.daemon_dir)
        cls.daemon = Daemon(cls.daemon_dir, cls.tls_config(cls.tokens_file, cls.audit_log))

    @classmethod
    def tearDownClass(cls):
        cls.daemon.stop()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    @classmethod
    def tls_config(cls, tokens_file, audit_log=None, client_ca=False):
        text = "tls:\n  cert: %s/server.pem\n  key: %s/server.key\n" % (cls.certs, cls.certs)
        if client_ca:
            text += "  client_ca: %s/ca.pem\n" % cls.certs
        text += "auth:\n  tokens_file: %s\n" % tokens_file
        if audit_log:
            text += "  audit_log: %s\n" % audit_log
        return text

    def tls_channel(self, address, client_cert=False):
        credentials = grpc.ssl_channel_credentials(
            root_certificates=read_file(os.path.join(self.certs, "ca.pem")),
            private_key=read_file(os.path.join(self.certs, "client.key")) if client_cert else None,
            certificate_chain=read_file(os.path.join(self.certs, "client.pem"))
            if client_cert else None)
        return grpc.secure_channel(address, credentials)

    def test_every_rpc_in_the_protos_is_in_the_roles_table(self):
        self.assertEqual(sorted(NEEDED_ROLE), sorted(self.by_path))

    def test_roles_matrix_over_tls(self):
        callers = [("no token", None)] + list(TOKENS.items()) + [("wrong token", WRONG_TOKEN)]
        wrong = []
        with self.tls_channel(self.daemon.address) as channel:
            for method in self.methods:
                needed = NEEDED_ROLE[method.path]
                for caller, token in callers:
                    allowed = caller in ("admin", needed)
                    code = call(channel, method, token, timeout=2.0)
                    if allowed == (code in DENIED):
                        wrong.append("%s as %s: %s (expected %s)" % (
                            method.path, caller, code, "allowed" if allowed else "denied"))
                    elif not allowed:
                        expected = (grpc.StatusCode.PERMISSION_DENIED if caller in TOKENS
                                    else grpc.StatusCode.UNAUTHENTICATED)
                        if code != expected:
                            wrong.append("%s as %s: %s, expected %s" % (method.path, caller,
                                                                        code, expected))
        self.assertEqual(wrong, [], "\n".join(wrong))

    def test_roles_matrix_plaintext_to_the_tls_port_never_connects(self):
        callers = [None] + list(TOKENS.values()) + [WRONG_TOKEN]
        codes = set()
        with grpc.insecure_channel(self.daemon.address) as channel:
            for method in self.methods:
                for token in callers:
                    codes.add(call(channel, method, token, timeout=2.0))
        self.assertEqual(codes, {grpc.StatusCode.UNAVAILABLE})

    def test_denials_name_the_role_needed(self):
        rollback = self.by_path["/exomap.v1.AdminService/Rollback"]
        with self.tls_channel(self.daemon.address) as channel:
            code, message = call_details(channel, rollback, TOKENS["controller"])
            self.assertEqual(code, grpc.StatusCode.PERMISSION_DENIED)
            self.assertEqual(message, "Rollback needs the admin role; this token has controller")
            code, message = call_details(channel, rollback)
            self.assertEqual(code, grpc.StatusCode.UNAUTHENTICATED)
            self.assertIn("Rollback needs the admin role", message)

    def test_audit_log_records_admin_rollback(self):
        rollback = self.by_path["/exomap.v1.AdminService/Rollback"]
        with self.tls_channel(self.daemon.address) as channel:
            call_details(channel, rollback, TOKENS["admin"], rollback.request(to_version=0))
            call_details(channel, rollback, TOKENS["uploader"], rollback.request(to_version=0))
        lines = read_file(self.audit_log).decode().splitlines()
        admin = [l for l in lines if 'who="admin-holder"' in l and "rpc=Rollback" in l]
        self.assertTrue(admin, lines)
        self.assertRegex(admin[-1], r'^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z rpc=Rollback '
                                    r'arg="to_version=0" who="admin-holder" role=admin '
                                    r'peer="ipv\d:[^"]+" status=\w+ ')
        denied = [l for l in lines if 'who="uploader-holder"' in l and "rpc=Rollback" in l]
        self.assertTrue(denied and "status=PERMISSION_DENIED" in denied[-1], lines)

    def test_sighup_reloads_tokens_without_restart(self):
        directory = os.path.join(self.tmp, "sighup")
        os.makedirs(directory)
        tokens_file = os.path.join(directory, "tokens")
        with open(tokens_file, "w") as f:
            f.write(tokens_file_text(TOKENS))
        daemon = Daemon(directory, self.tls_config(tokens_file))
        list_sessions = self.by_path["/exomap.v1.AdminService/ListSessions"]
        try:
            with self.tls_channel(daemon.address) as channel:
                self.assertEqual(call(channel, list_sessions, TOKENS["admin"]), grpc.StatusCode.OK)
                with open(tokens_file, "w") as f:
                    f.write(tokens_file_text({"admin": "adm-token-2"}))
                daemon.process.send_signal(signal.SIGHUP)
                deadline = time.time() + 10
                while (call(channel, list_sessions, "adm-token-2") != grpc.StatusCode.OK
                       and time.time() < deadline):
                    time.sleep(0.1)
                self.assertEqual(call(channel, list_sessions, "adm-token-2"), grpc.StatusCode.OK)
                self.assertEqual(call(channel, list_sessions, TOKENS["admin"]),
                                 grpc.StatusCode.UNAUTHENTICATED)

                with open(tokens_file, "w") as f:
                    f.write("admin someone nothex\n")
                daemon.process.send_signal(signal.SIGHUP)
                deadline = time.time() + 10
                while "tokens not reloaded" not in daemon.stderr() and time.time() < deadline:
                    time.sleep(0.1)
                self.assertIn("tokens not reloaded", daemon.stderr())
                self.assertIn(tokens_file + ":1:", daemon.stderr())
                self.assertEqual(call(channel, list_sessions, "adm-token-2"), grpc.StatusCode.OK)
            self.assertIsNone(daemon.process.poll(), "SIGHUP must not stop exomapd")
        finally:
            daemon.stop()

    def test_bad_tokens_file_is_a_startup_error_naming_the_line(self):
        directory = os.path.join(self.tmp, "badtokens")
        os.makedirs(directory)
        tokens_file = os.path.join(directory, "tokens")
        with open(tokens_file, "w") as f:
            f.write(tokens_file_text(TOKENS, "root intruder " + sha256_hex("x") + "\n"))
        config = os.path.join(directory, "exomapd.yaml")
        with open(config, "w") as f:
            f.write(self.tls_config(tokens_file))
        result = subprocess.run([EXOMAPD, "--config", config, "--store",
                                 os.path.join(directory, "s.db"), "--listen", "127.0.0.1:0"],
                                capture_output=True, timeout=60)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(("%s:5: unknown role 'root'" % tokens_file).encode(), result.stderr)

    def test_non_loopback_listen_without_tls_and_tokens_is_refused(self):
        directory = os.path.join(self.tmp, "refuse")
        os.makedirs(directory)
        tls_only = os.path.join(directory, "tls-only.yaml")
        with open(tls_only, "w") as f:
            f.write("tls:\n  cert: %s/server.pem\n  key: %s/server.key\n" % (self.certs, self.certs))
        for listen in ("0.0.0.0:0", "[::]:0", "192.0.2.1:50051"):
            for args in ([], ["--config", tls_only]):
                result = subprocess.run([EXOMAPD, "--store", os.path.join(directory, "s.db"),
                                         "--listen", listen] + args,
                                        capture_output=True, timeout=60)
                self.assertNotEqual(result.returncode, 0, (listen, args))
                self.assertIn(b"reachable from other machines", result.stderr, (listen, args))
                self.assertFalse(os.path.exists(os.path.join(directory, "s.db")))
        # With both TLS and tokens a wildcard address is served.
        both = Daemon(directory, self.tls_config(self.tokens_file), listen="0.0.0.0:0")
        both.stop()

    def test_exactly_one_listening_port_the_printed_one(self):
        directory = os.path.join(self.tmp, "ports")
        os.makedirs(directory)
        daemon = Daemon(directory, "")  # the zero-config default: plaintext loopback
        try:
            printed = int(daemon.address.rsplit(":", 1)[1])
            self.assertEqual(listening_tcp_ports(daemon.process.pid), [printed])
            # And the zero-config default still lets everyone call everything.
            with grpc.insecure_channel(daemon.address) as channel:
                for method in self.methods:
                    self.assertNotIn(call(channel, method, timeout=2.0), DENIED, method.path)
        finally:
            daemon.stop()
        ports = listening_tcp_ports(self.daemon.process.pid)
        self.assertEqual(ports, [int(self.daemon.address.rsplit(":", 1)[1])])

    def test_hostile_strings_get_short_escaped_errors_and_never_reach_the_log(self):
        """Ids, tokens and labels of 1-4 MiB, or with a newline and an ANSI escape, get our
        INVALID_ARGUMENT / NOT_FOUND with a short message; the log gains neither."""
        directory = os.path.join(self.tmp, "hostile")
        os.makedirs(directory)
        daemon = Daemon(directory, "")
        injected = "x\nINJECTED-LINE \x1b[31mred"
        values = [injected, injected + "a" * (1 << 20), "b" * (4 << 20) + injected]
        p = self.by_path
        requests = []
        for value in values:
            requests += [
                (p["/exomap.v1.SessionService/GetSession"], {"id": value}),
                (p["/exomap.v1.AdminService/DeleteSession"], {"id": value}),
                (p["/exomap.v1.AdminService/RemergeSession"], {"id": value}),
                (p["/exomap.v1.MapService/GetTrajectory"], {"session_id": value}),
                (p["/exomap.v1.AdminService/ListSessions"], {"page_token": value}),
            ]
        try:
            with grpc.insecure_channel(daemon.address) as channel:
                for method, fields in requests:
                    code, message = call_details(channel, method, None, method.request(**fields))
                    what = "%s %s" % (method.path, list(fields))
                    self.assertIn(code, (grpc.StatusCode.INVALID_ARGUMENT,
                                         grpc.StatusCode.NOT_FOUND), what + ": " + message[:300])
                    self.assertLess(len(message), 1100, what)
                    self.assertNotIn("\n", message, what)
                    self.assertNotIn("\x1b", message, what)
                watch = p["/exomap.v1.SessionService/WatchSession"]
                upload = p["/exomap.v1.SessionService/UploadSession"]
                for value in values:
                    with self.assertRaises(grpc.RpcError) as raised:
                        next(channel.unary_stream(
                            watch.path, request_serializer=watch.request.SerializeToString,
                            response_deserializer=watch.response.FromString)(
                                watch.request(id=value), timeout=10))
                    header = upload.request()
                    header.header.id = value
                    header.header.name = value[:200]
                    with self.assertRaises(grpc.RpcError) as uploaded:
                        channel.stream_unary(
                            upload.path, request_serializer=upload.request.SerializeToString,
                            response_deserializer=upload.response.FromString)(
                                iter([header]), timeout=10)
                    for error in (raised.exception, uploaded.exception):
                        self.assertEqual(error.code(), grpc.StatusCode.INVALID_ARGUMENT,
                                         error.details()[:300])
                        self.assertLess(len(error.details()), 1100)
                        self.assertNotIn("\x1b", error.details())
        finally:
            daemon.stop()
        log = daemon.stderr()
        self.assertNotIn("\x1b", log)
        self.assertFalse([l for l in log.splitlines() if l.startswith("INJECTED")], log[-2000:])
        self.assertLess(len(log), 200000, "client strings are bounded in the log too")

    def test_an_upload_message_that_does_not_parse_is_named_not_taken_for_the_end(self):
        """Bytes that are not an UploadSessionRequest: gRPC's own reader would end the stream
        silently ("upload stream is empty"); exomapd says the message could not be read."""
        directory = os.path.join(self.tmp, "unparsable")
        os.makedirs(directory)
        daemon = Daemon(directory, "")
        upload = self.by_path["/exomap.v1.SessionService/UploadSession"]
        try:
            with grpc.insecure_channel(daemon.address) as channel:
                send = channel.stream_unary(upload.path, request_serializer=None,
                                            response_deserializer=upload.response.FromString)
                for garbage in (b"\xff\xff\xff\xff", b"\x0a\x05ab"):
                    with self.assertRaises(grpc.RpcError) as raised:
                        send(iter([garbage]), timeout=10)
                    self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT)
                    self.assertEqual(raised.exception.details(),
                                     "the first message of the upload could not be read (not a "
                                     "valid UploadSessionRequest?)")
                with self.assertRaises(grpc.RpcError) as empty:
                    send(iter([]), timeout=10)
                self.assertIn("upload stream is empty", empty.exception.details())
        finally:
            daemon.stop()

    def test_a_unary_request_that_does_not_parse_is_invalid_argument_naming_its_type(self):
        """Bytes that are not the method's request message: gRPC alone answers INTERNAL with
        no text; exomapd answers INVALID_ARGUMENT and names the message it expected, for
        every unary RPC, and keeps serving."""
        directory = os.path.join(self.tmp, "unparsable-unary")
        os.makedirs(directory)
        daemon = Daemon(directory, "")
        unary = [m for m in self.methods if not m.client_streaming and not m.server_streaming
                 and m.path.startswith("/exomap.")]
        self.assertGreater(len(unary), 5)
        try:
            with grpc.insecure_channel(daemon.address) as channel:
                for method in unary:
                    send = channel.unary_unary(method.path, request_serializer=None,
                                               response_deserializer=None)
                    with self.assertRaises(grpc.RpcError, msg=method.path) as raised:
                        send(b"\xff\xff\xff\xff", timeout=10)
                    self.assertEqual(raised.exception.code(), grpc.StatusCode.INVALID_ARGUMENT,
                                     method.path)
                    self.assertIn("could not be read as the message " + method.request.DESCRIPTOR.full_name,
                                  raised.exception.details(), method.path)
                listing = self.by_path["/exomap.v1.AdminService/ListSessions"]
                self.assertEqual(call(channel, listing), grpc.StatusCode.OK, "still serving")
        finally:
            daemon.stop()

    def test_a_renewed_server_certificate_is_served_without_a_restart(self):
        """The certificate files are replaced by ones from another CA (a renewal with a new
        issuer, so the change is visible to a client): within tls.reload_seconds new
        connections get the new certificate, and the daemon never restarted."""
        directory = os.path.join(self.tmp, "renewal")
        old, new, live = (os.path.join(directory, d) for d in ("old", "new", "live"))
        for d in (old, new, live):
            os.makedirs(d)
        make_certificates(old)
        make_certificates(new)
        for name in ("server.pem", "server.key"):
            shutil.copy(os.path.join(old, name), os.path.join(live, name))
        config = ("tls:\n  cert: %s/server.pem\n  key: %s/server.key\n  reload_seconds: 1\n"
                  % (live, live))
        daemon = Daemon(directory, config)
        listing = self.by_path["/exomap.v1.AdminService/ListSessions"]

        def code_with_ca(ca_dir):
            credentials = grpc.ssl_channel_credentials(
                root_certificates=read_file(os.path.join(ca_dir, "ca.pem")))
            with grpc.secure_channel(daemon.address, credentials,
                                     options=[("grpc.use_local_subchannel_pool", 1)]) as channel:
                return call(channel, listing, timeout=3.0)

        try:
            self.assertEqual(code_with_ca(old), grpc.StatusCode.OK)
            self.assertNotEqual(code_with_ca(new), grpc.StatusCode.OK)
            pid = daemon.process.pid
            for name in ("server.key", "server.pem"):
                shutil.copy(os.path.join(new, name), os.path.join(live, name) + ".tmp")
                os.replace(os.path.join(live, name) + ".tmp", os.path.join(live, name))
            deadline = time.time() + 20
            while code_with_ca(new) != grpc.StatusCode.OK and time.time() < deadline:
                time.sleep(0.5)
            self.assertEqual(code_with_ca(new), grpc.StatusCode.OK, daemon.stderr()[-2000:])
            self.assertNotEqual(code_with_ca(old), grpc.StatusCode.OK)
            self.assertIsNone(daemon.process.poll())
            self.assertEqual(daemon.process.pid, pid)
        finally:
            daemon.stop()

    def test_client_certificates_are_required_and_cn_entries_give_roles(self):
        directory = os.path.join(self.tmp, "mtls")
        os.makedirs(directory)
        tokens_file = os.path.join(directory, "tokens")
        with open(tokens_file, "w") as f:
            f.write(tokens_file_text(TOKENS, "uploader recorder cn:recorder.lab\n"))
        daemon = Daemon(directory, self.tls_config(tokens_file, client_ca=True))
        get_session = self.by_path["/exomap.v1.SessionService/GetSession"]
        rollback = self.by_path["/exomap.v1.AdminService/Rollback"]
        try:
            with self.tls_channel(daemon.address) as channel:  # no client certificate
                self.assertEqual(call(channel, get_session, TOKENS["admin"]),
                                 grpc.StatusCode.UNAVAILABLE)
            with self.tls_channel(daemon.address, client_cert=True) as channel:
                self.assertNotIn(call(channel, get_session), DENIED)
                code, message = call_details(channel, rollback)
                self.assertEqual(code, grpc.StatusCode.PERMISSION_DENIED)
                self.assertEqual(message,
                                 "Rollback needs the admin role; this certificate has uploader")
                self.assertNotIn(call(channel, rollback, TOKENS["admin"]), DENIED)
                self.assertEqual(call(channel, get_session, WRONG_TOKEN),
                                 grpc.StatusCode.UNAUTHENTICATED)
        finally:
            daemon.stop()

    def test_cli_speaks_tls_and_sends_the_token(self):
        if not EXOMAP_CLI:
            raise AssertionError("environment variable EXOMAP_CLI is not set")
        base = [EXOMAP_CLI, "--server", self.daemon.address, "--tls-ca",
                os.path.join(self.certs, "ca.pem")]
        env = dict(os.environ)
        env.pop("EXOMAP_TOKEN", None)
        ok = subprocess.run(base + ["--token", TOKENS["admin"], "sessions", "list"],
                            capture_output=True, env=env, timeout=60)
        self.assertEqual(ok.returncode, 0, ok.stderr)
        env["EXOMAP_TOKEN"] = TOKENS["controller"]
        denied = subprocess.run(base + ["sessions", "list"], capture_output=True, env=env,
                                timeout=60)
        self.assertEqual(denied.returncode, 1)
        self.assertIn(b"ListSessions needs the admin role; this token has controller",
                      denied.stderr)
        plaintext = subprocess.run([EXOMAP_CLI, "--server", self.daemon.address, "--token",
                                    TOKENS["admin"], "sessions", "list"],
                                   capture_output=True, env=env, timeout=60)
        self.assertEqual(plaintext.returncode, 1)
        health = subprocess.run(base + ["health"], capture_output=True, env=env, timeout=60)
        self.assertEqual(health.returncode, 0, health.stderr)
        missing = subprocess.run([EXOMAP_CLI, "--tls-ca", "/nonexistent.pem", "health"],
                                 capture_output=True, env=env, timeout=60)
        self.assertEqual(missing.returncode, 2)
        self.assertIn(b"/nonexistent.pem", missing.stderr)


if __name__ == "__main__":
    unittest.main()
