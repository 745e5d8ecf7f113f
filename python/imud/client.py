"""imud.Client: a blocking client of the imud socket protocol (docs/protocol.md).

One request at a time, each answered before the next is sent; objects that arrive while a
reply is awaited (stream data of a watch, device events) are set aside, in order, for
:meth:`Client.read` and the :class:`Watch` iterator. Not thread-safe: use one Client per thread.
"""
from __future__ import annotations

import collections
import json
import re
import socket
import time
from typing import Any, Deque, Dict, Iterable, List, Mapping, Optional, Tuple, Union, overload

from .errors import ConnectionClosed, ConnectionError, Error, ProtocolError, RequestError
from .errors import TimeoutError
from .paths import default_socket_path

__all__ = ["Client", "Watch", "STREAMS", "MAX_REQUEST_BYTES", "MAX_LINE_BYTES", "PROTO_MAJOR"]

#: A protocol object: the decoded JSON object of one line; ``obj["class"]`` names its type.
Object = Dict[str, Any]

#: The WATCH streams, named as the WATCH attributes that switch them on (docs/protocol.md 4.3):
#: ``raw`` and ``corrected`` give IMU objects (``kind`` ``"raw"`` / ``"corrected"``),
#: ``attitude`` ATT objects, ``bias`` BIAS objects.
STREAMS = ("raw", "corrected", "attitude", "bias")
#: Longest request line the daemon accepts, without the newline.
MAX_REQUEST_BYTES = 1024
#: Longest line accepted from the daemon (as imuctl's C++ client).
MAX_LINE_BYTES = 4 * 1024 * 1024
#: The protocol major version this client speaks.
PROTO_MAJOR = 1

_NAME = re.compile(r"[A-Z]{1,16}\Z")
_RECV_BYTES = 65536


class _Default:
    """The type of :data:`_CLIENT_TIMEOUT`."""

    def __repr__(self) -> str:
        return "<the client's timeout>"


#: Default of the ``timeout`` arguments: the timeout the Client was made with.
_CLIENT_TIMEOUT = _Default()
Timeout = Union[float, None, _Default]


def _request_line(name: str, args: Optional[Mapping[str, Any]]) -> str:
    if not _NAME.match(name):
        raise ValueError("request name must be 1 to 16 upper-case ASCII letters, got %r" % name)
    if not args:
        return "?%s;" % name
    text = json.dumps(dict(args), separators=(",", ":"), ensure_ascii=False, allow_nan=False)
    return "?%s=%s;" % (name, text)


class Client:
    """A connection to the imud daemon.

    ``path`` is the daemon's socket; ``None`` follows the protocol's rule
    (:func:`imud.default_socket_path`: ``$IMUD_SOCKET`` if set and not empty, else
    ``/run/imud/imud.sock`` as root, else ``$XDG_RUNTIME_DIR/imud/imud.sock``, else
    ``/tmp/imud-<uid>/imud.sock``). ``timeout`` (seconds; ``None`` waits forever) bounds the
    connect, every reply and, by default, the wait for each object of a watch.

    The VERSION object the daemon sends on connect is :attr:`version`. Raises
    :class:`imud.ConnectionError` (naming the path) when nobody answers on the socket,
    :class:`imud.TimeoutError` when no VERSION comes in time and :class:`imud.ProtocolError`
    when the daemon speaks another ``proto_major``.

    Use it as a context manager (``with imud.Client() as c:``) or call :meth:`close`.
    """

    def __init__(self, path: Optional[str] = None, timeout: Optional[float] = 5.0) -> None:
        #: The socket path connected to.
        self.path: str = default_socket_path() if path is None else path
        #: Default timeout, in seconds (None: wait forever).
        self.timeout: Optional[float] = timeout
        #: The VERSION object of the daemon (``release``, ``rev``, ``proto_major``, ...).
        self.version: Object = {}
        self._sock: Optional[socket.socket] = None
        self._partial = b""                            # bytes after the last newline
        self._lines: Deque[bytes] = collections.deque()  # complete lines not yet decoded
        self._pending: Deque[Object] = collections.deque()  # objects set aside for read()
        self._watch: Object = {}                       # the WATCH in force, as last replied
        self._connect()

    # ---------------------------------------------------------------- connection

    def _connect(self) -> None:
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        try:
            sock.settimeout(self.timeout)
            sock.connect(self.path)
        except socket.timeout:
            sock.close()
            raise TimeoutError("cannot connect to imud at %s: timed out after %g s"
                               % (self.path, self.timeout or 0)) from None
        except OSError as e:
            sock.close()
            raise ConnectionError(
                "cannot connect to imud at %s: %s (is imud running? Client(path=...) or "
                "$IMUD_SOCKET selects another socket)" % (self.path, e.strerror or e),
                self.path, e.errno) from None
        self._sock = sock
        try:
            first = self._read_socket(self._deadline(_CLIENT_TIMEOUT))
            if first is None:
                raise TimeoutError("imud at %s sent no VERSION within %g s"
                                   % (self.path, self.timeout or 0))
            if first.get("class") == "ERROR":
                raise ConnectionError("imud at %s refused the connection: %s"
                                      % (self.path, first.get("message", "")), self.path)
            if first.get("class") != "VERSION":
                raise ProtocolError("imud at %s greeted with %s, not VERSION"
                                    % (self.path, first.get("class")))
            if first.get("proto_major") != PROTO_MAJOR:
                raise ProtocolError("imud at %s speaks protocol %s.%s; this client speaks %d.x"
                                    % (self.path, first.get("proto_major"),
                                       first.get("proto_minor"), PROTO_MAJOR))
        except BaseException:
            self.close()
            raise
        self.version = first

    def close(self) -> None:
        """Closes the connection (a watch ends with it). Calling it again does nothing."""
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    @property
    def closed(self) -> bool:
        """True once :meth:`close` was called or the connection was lost."""
        return self._sock is None

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._sock is None else "release %s" % self.version.get("release")
        return "<imud.Client %s (%s)>" % (self.path, state)

    # ---------------------------------------------------------------- reading

    def _deadline(self, timeout: Timeout) -> Optional[float]:
        t = self.timeout if isinstance(timeout, _Default) else timeout
        return None if t is None else time.monotonic() + t

    def _socket(self) -> socket.socket:
        if self._sock is None:
            raise ConnectionError("the connection to imud at %s is closed" % self.path, self.path)
        return self._sock

    def _fail(self, error: Error) -> Error:
        """Closes the connection and returns `error` to raise."""
        self.close()
        return error

    def _next_line(self) -> Optional[Object]:
        while self._lines:
            line = self._lines.popleft().strip(b" \t\r")
            if not line:
                continue
            try:
                obj = json.loads(line.decode("utf-8", "replace"))
            except ValueError:
                obj = None
            if not isinstance(obj, dict):
                raise ProtocolError("imud at %s sent a line that is not a JSON object: %r"
                                    % (self.path, line[:80]))
            return obj
        return None

    def _read_socket(self, deadline: Optional[float]) -> Optional[Object]:
        """The next object from the socket, or None when none is complete by `deadline`."""
        while True:
            obj = self._next_line()
            if obj is not None:
                return obj
            sock = self._socket()
            sock.settimeout(None if deadline is None else max(0.0, deadline - time.monotonic()))
            try:
                chunk = sock.recv(_RECV_BYTES)
            except (socket.timeout, BlockingIOError):
                return None
            except ConnectionResetError:
                raise self._fail(ConnectionClosed("imud at %s reset the connection" % self.path,
                                                  self.path)) from None
            except OSError as e:
                raise self._fail(ConnectionError("cannot read from imud at %s: %s"
                                                 % (self.path, e.strerror or e),
                                                 self.path, e.errno)) from None
            if not chunk:
                raise self._fail(ConnectionClosed("imud at %s closed the connection"
                                                  % self.path, self.path))
            parts = (self._partial + chunk).split(b"\n")
            self._partial = parts.pop()
            self._lines.extend(parts)
            if len(self._partial) > MAX_LINE_BYTES:
                raise self._fail(ProtocolError("imud at %s sent a line longer than %d bytes"
                                               % (self.path, MAX_LINE_BYTES)))

    def read(self, timeout: Timeout = _CLIENT_TIMEOUT) -> Optional[Object]:
        """The next object that was not a reply: first those set aside while replies were
        awaited, then new ones from the socket. ``None`` when none arrives within ``timeout``
        seconds (default: the client's timeout; ``None`` waits forever). Raises
        :class:`imud.ConnectionClosed` when the daemon closes the connection."""
        if self._pending:
            return self._pending.popleft()
        return self._read_socket(self._deadline(timeout))

    # ---------------------------------------------------------------- requests

    def _send(self, *lines: str) -> None:
        data = b""
        for line in lines:
            raw = line.encode("utf-8")
            if len(raw) > MAX_REQUEST_BYTES:
                raise ValueError("request longer than %d bytes (imud's limit): %s..."
                                 % (MAX_REQUEST_BYTES, line[:60]))
            data += raw + b"\n"
        sock = self._socket()
        sock.settimeout(self.timeout)
        try:
            sock.sendall(data)
        except socket.timeout:
            raise self._fail(TimeoutError("imud at %s does not read requests (timed out after "
                                          "%g s)" % (self.path, self.timeout or 0))) from None
        except (BrokenPipeError, ConnectionResetError):
            raise self._fail(ConnectionClosed("imud at %s closed the connection" % self.path,
                                              self.path)) from None
        except OSError as e:
            raise self._fail(ConnectionError("cannot send to imud at %s: %s"
                                             % (self.path, e.strerror or e),
                                             self.path, e.errno)) from None

    def _expect(self, cls: str, line: str, deadline: Optional[float]) -> Object:
        """Reads until the reply of class `cls` to `line`; other objects are set aside. An
        ERROR raises RequestError. A timeout closes the connection (the reply may still come,
        and would be taken for the reply to a later request)."""
        while True:
            obj = self._read_socket(deadline)
            if obj is None:
                raise self._fail(TimeoutError("no %s reply to %s from imud at %s in time "
                                              "(connection closed)" % (cls, line, self.path)))
            kind = obj.get("class")
            if kind == cls:
                return obj
            if kind == "ERROR":
                raise RequestError(str(obj.get("message", "")), line, obj)
            self._pending.append(obj)

    def request(self, name: str, args: Optional[Mapping[str, Any]] = None,
                expect: Optional[str] = None, timeout: Timeout = _CLIENT_TIMEOUT) -> Object:
        """Sends ``?NAME;`` (or ``?NAME={args};``) and returns the first reply object of class
        ``expect`` (default: ``name``); the objects that arrive before it are set aside for
        :meth:`read`. For requests the methods below do not cover (``?ADD``, ``?REMOVE``).

        Raises :class:`imud.RequestError` with the daemon's message when it answers ERROR,
        ``ValueError`` for a bad name or a line longer than 1024 bytes.
        """
        line = _request_line(name, args)
        self._send(line)
        reply = self._expect(expect or name, line, self._deadline(timeout))
        if reply.get("class") == "WATCH":
            self._watch = reply  # (its DEVICES, which follows, will be read as a stream object)
        return reply

    def _exchange(self, name: str, args: Optional[Mapping[str, Any]], cls: str,
                  also_stream: bool = False) -> List[Object]:
        """Sends a request answered by any number of `cls` objects, followed by ?VERSION;
        replies come in request order, so the objects before the VERSION reply are the
        answer. An ERROR raises RequestError once the VERSION reply is in."""
        line = _request_line(name, args)
        self._send(line, "?VERSION;")
        deadline = self._deadline(_CLIENT_TIMEOUT)
        replies: List[Object] = []
        error: Optional[Object] = None
        while True:
            obj = self._read_socket(deadline)
            if obj is None:
                raise self._fail(TimeoutError("no reply to %s from imud at %s in time "
                                              "(connection closed)" % (line, self.path)))
            kind = obj.get("class")
            if kind == "VERSION":
                break
            if kind == "ERROR" and error is None:
                error = obj
            elif kind == cls:
                replies.append(obj)
                if also_stream:
                    self._pending.append(obj)
            else:
                self._pending.append(obj)
        if error is not None:
            raise RequestError(str(error.get("message", "")), line, error)
        return replies

    def _device(self, device: Optional[str]) -> str:
        """`device`, or the daemon's only device."""
        if device:
            return device
        paths = [str(d.get("path", "")) for d in self.devices()]
        if not paths:
            raise Error("imud at %s has no devices" % self.path)
        if len(paths) > 1:
            raise Error("imud at %s has several devices (%s): name one with device="
                        % (self.path, ", ".join(paths)))
        return paths[0]

    def devices(self) -> List[Object]:
        """The DEVICE objects of ``?DEVICES`` (``path``, ``uri``, ``driver``, ``state``,
        ``rate``, ``samples``, ...; docs/protocol.md 5.6)."""
        return list(self.request("DEVICES")["devices"])

    def poll(self, device: Optional[str] = None) -> Object:
        """The POLL object of ``?POLL``: the latest ``imu``, ``corrected``, ``att`` and
        ``bias`` objects of every device (or of ``device``)."""
        return self.request("POLL", {"device": device} if device else None)

    def biases(self, device: Optional[str] = None) -> List[Object]:
        """The BIAS objects of ``?BIAS``: one per device with an estimate (or only
        ``device``'s). Raises :class:`imud.RequestError` (``no bias estimate yet``, ``no device
        'x'``) as the daemon does."""
        watching = bool(self._watch.get("enable")) and bool(self._watch.get("bias"))
        if watching:
            # Streamed BIAS objects could not be told from the reply's: ?POLL has the same
            # objects in its "bias" array. Empty: ?BIAS below gives the daemon's ERROR.
            found = [b for b in self.poll(device).get("bias", []) if isinstance(b, dict)]
            if found:
                return found
        latest: Dict[str, Object] = {}
        # (Watching, an estimate may appear between the two requests: then the BIAS objects
        # all go to the watch too, and the latest of each device is the answer.)
        for obj in self._exchange("BIAS", {"device": device} if device else None, "BIAS",
                                  also_stream=watching):
            latest[str(obj.get("device", ""))] = obj
        return list(latest.values())

    def bias(self, device: Optional[str] = None) -> Object:
        """The BIAS object of ``?BIAS`` for ``device`` (default: the only device with an
        estimate): ``gyro_x``, ``gyro_y``, ``gyro_z`` and ``sigma`` in deg/s, ``method``,
        ``stationary``, ``seq``, ``t_ns``. Raises :class:`imud.RequestError` with the daemon's
        message (``no bias estimate yet``, ``no device 'x'``), :class:`imud.Error` when
        ``device`` is not given and several devices have an estimate (see :meth:`biases`)."""
        found = self.biases(device)
        if device:
            found = [b for b in found if b.get("device") == device] or found
        if len(found) > 1:
            raise Error("imud at %s has bias estimates of several devices (%s): name one with "
                        "device=, or use biases()"
                        % (self.path, ", ".join(str(b.get("device")) for b in found)))
        if not found:  # the daemon answers ERROR instead; this would be a daemon bug
            raise ProtocolError("imud at %s answered ?BIAS with nothing" % self.path)
        return found[0]

    @overload
    def get(self, name: None = None, device: Optional[str] = None) -> List[Object]: ...

    @overload
    def get(self, name: str, device: Optional[str] = None) -> Object: ...

    def get(self, name: Optional[str] = None,
            device: Optional[str] = None) -> Union[Object, List[Object]]:
        """``?GET``: without ``name`` the list of the device's control objects (``name``,
        ``type``, ``value``, ``default``, ``unit``, ``doc``, ``min``/``max``, ``menu``...;
        docs/protocol.md 5.7), with ``name`` that one control object. ``device`` defaults to
        the daemon's only device."""
        args: Dict[str, Any] = {"device": self._device(device)}
        if name is not None:
            args["name"] = name
        controls = list(self.request("GET", args, "CONTROLS")["controls"])
        if name is None:
            return controls
        for c in controls:
            if c.get("name") == name:
                return c
        raise ProtocolError("imud at %s answered ?GET of %r without it" % (self.path, name))

    def set(self, name: str, value: Any, device: Optional[str] = None) -> Object:
        """``?SET`` one control to ``value`` (bool, number or string, by the control's type)
        and returns the control object as it is now. Privileged: the daemon refuses it (an
        :class:`imud.RequestError` ``permission denied: ...``) unless this process is root,
        runs as the daemon's user or is in its privileged group. ``device`` defaults to the
        daemon's only device."""
        for c in self.set_controls({name: value}, device):
            if c.get("name") == name:
                return c
        raise ProtocolError("imud at %s answered ?SET of %r without it" % (self.path, name))

    def set_controls(self, controls: Mapping[str, Any],
                     device: Optional[str] = None) -> List[Object]:
        """``?SET`` several controls at once (all are checked before any is applied; one bad
        value changes nothing) and returns their control objects as they are now."""
        args = {"device": self._device(device), "controls": dict(controls)}
        return list(self.request("SET", args, "CONTROLS")["controls"])

    def reset(self, device: Optional[str] = None) -> List[str]:
        """``?RESET`` (privileged): restarts the estimator of ``device`` (default: of every
        device), forgetting the learned bias. Returns the devices reset."""
        replies = self._exchange("RESET", {"device": device} if device else None, "RESET")
        return [str(r.get("device", "")) for r in replies]

    # ---------------------------------------------------------------- watching

    def watch(self, device: Optional[str] = None, streams: Iterable[str] = ("attitude",),
              rate: Optional[float] = None, decimate: Optional[int] = None,
              timeout: Timeout = _CLIENT_TIMEOUT, lin_acc: bool = False,
              batch_ms: float = 0) -> "Watch":
        """Starts streaming (``?WATCH``) and returns the :class:`Watch`, an iterator of the
        objects that arrive.

        ``device``: only this device (a ``path`` of :meth:`devices`); ``None``: all devices.
        ``streams``: which of ``"raw"``, ``"corrected"`` (IMU objects of that ``kind``),
        ``"attitude"`` (ATT) and ``"bias"`` (BIAS), the WATCH attributes of those names; the
        others are switched off. ``rate``: at most this many samples per second per device
        (Hz); ``decimate``: every N-th sample; neither: every sample. ``timeout``: how long
        the iterator waits for each object before raising :class:`imud.TimeoutError`
        (default: the client's; ``None``: forever). ``lin_acc``: the corrected IMU objects
        also carry ``lin_acc_x/y/z`` (m/s², gravity removed, East-North-Up). ``batch_ms``: the
        daemon holds this connection's objects up to that long (0 to 1000 ms) and sends them
        together, far cheaper at high rates when per-sample latency does not matter.

        Each call replaces the watch of this connection completely (the protocol keeps
        attributes not given; this method gives them all). Objects of an earlier watch that
        were not read yet are dropped. Raises :class:`imud.RequestError` with the daemon's
        message for an unknown device or a bad rate, ``ValueError`` for an unknown stream.
        """
        wanted = (streams,) if isinstance(streams, str) else tuple(streams)
        unknown = [s for s in wanted if s not in STREAMS]
        if unknown:
            raise ValueError("unknown stream %r (the streams are %s)"
                             % (unknown[0], ", ".join(STREAMS)))
        args: Dict[str, Any] = {"enable": True, "device": device or ""}
        for s in STREAMS:
            args[s] = s in wanted
        args["lin_acc"] = bool(lin_acc)
        # Given when set, and once more as 0 to clear it (a daemon older than batch_ms
        # refuses the key: leave it out for those who do not use it).
        if batch_ms or getattr(self, "_batched", False):
            args["batch_ms"] = batch_ms
        self._batched = bool(batch_ms)
        if rate is not None:
            args["rate"] = rate
        if decimate is not None:
            args["decimate"] = decimate
        if rate is None and decimate is None:
            args["decimate"] = 1  # replaces a rate an earlier watch set
        settings, devices = self._set_watch(args)
        return Watch(self, settings, devices, timeout)

    def unwatch(self) -> None:
        """Stops streaming (``?WATCH={"enable":false}``); objects not read yet are dropped."""
        self._set_watch({"enable": False})

    def _set_watch(self, args: Mapping[str, Any]) -> Tuple[Object, List[Object]]:
        line = _request_line("WATCH", args)
        self._send(line)
        deadline = self._deadline(_CLIENT_TIMEOUT)
        settings = self._expect("WATCH", line, deadline)
        self._pending.clear()  # all of it came before the reply: the old watch's
        self._watch = settings
        devices = self._expect("DEVICES", line, deadline)
        return settings, list(devices.get("devices", []))


class Watch:
    """The objects of a watch, as :meth:`Client.watch` started it: an iterator of dicts.

    It yields every object that is not a reply, in the order they arrived: IMU, ATT and BIAS
    objects (docs/protocol.md 5.1-5.3, dispatch on ``obj["class"]``), DEVICE objects with an
    ``event`` when a device is added, removed or changes state, and OVERFLOW objects
    (``device``, ``lost``) when this client read too slowly and the daemon dropped samples for
    it. Objects of classes it does not know are yielded too; ignore them.

    ``next()`` waits at most the watch's timeout for an object and raises
    :class:`imud.TimeoutError` when none came (the watch goes on; iterating again waits
    again); it raises :class:`imud.ConnectionClosed` when the daemon goes away. Reading
    replies with the same client (``bias()``, ``get()``...) while watching is fine: objects
    that arrive meanwhile are kept for the iterator.

    As a context manager it stops the watch (``?WATCH={"enable":false}``) on exit.
    """

    def __init__(self, client: Client, settings: Object, devices: List[Object],
                 timeout: Timeout) -> None:
        self.client = client
        #: The WATCH object the daemon replied: the watch in force, every attribute filled in.
        self.settings: Object = settings
        #: The DEVICE objects of the DEVICES that followed the WATCH reply.
        self.devices: List[Object] = devices
        self._timeout = timeout

    def __iter__(self) -> "Watch":
        return self

    def __next__(self) -> Object:
        obj = self.client.read(self._timeout)
        if obj is None:
            t = self.client.timeout if isinstance(self._timeout, _Default) else self._timeout
            raise TimeoutError("no object from imud at %s within %g s"
                               % (self.client.path, t or 0))
        return obj

    def close(self) -> None:
        """Stops the watch, if the connection is still open."""
        if not self.client.closed:
            self.client.unwatch()

    def __enter__(self) -> "Watch":
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        try:
            self.close()
        except Error:
            if exc_type is None:
                raise  # else the exception that ended the with block is the one to see
