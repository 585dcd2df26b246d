//! A TCPROS service server that keeps persistent connections, as roscpp does.
//!
//! rosrust 0.9.12's server answers one request per TCP connection (its
//! request loop has a TODO for retained connections), so a rospy
//! `ServiceProxy(..., persistent=True)` fails on its second call with
//! "unable to receive data from sender" (issue 11). [`ServiceServer`] is a
//! drop-in for `rosrust::service`: same handler signature, same name
//! resolution (namespace, remapping, `~`), the same advertised host and bind
//! address, and it registers with the master like rosrust does; on drop it
//! unregisters and closes its connections.
//!
//! Protocol (wiki.ros.org/ROS/TCPROS, ros_comm's roscpp/rospy):
//! - the client sends its connection header: `callerid`, `service`,
//!   `md5sum` (`*` matches any), optionally `persistent=1` and `probe=1`;
//! - a bad header (missing field, wrong service name, md5sum mismatch, over
//!   the size cap) gets a header with only `error=...`, then the
//!   connection is closed;
//! - otherwise the server answers with `callerid`, `md5sum`, `type`,
//!   `request_type`, `response_type`; a probe (`rosservice info/type`,
//!   rosrust's `wait_for_service`) is closed right after;
//! - then requests: 4-byte little-endian length + body; answers: ok byte 1,
//!   length, response, or ok byte 0, length, error text (the handler's
//!   `Err`). Persistent connections loop until the client closes; others are
//!   closed after one answer (rosrust's client reads until end of stream).
//!
//! Bounds ([`Limits`]): headers over 64 KiB and requests over 8 MiB are
//! refused with an error naming the size and the limit; the request body is
//! read in chunks as it arrives, so a claimed size is not allocated up
//! front. The header must arrive within 10 s of connecting, a non-persistent
//! request within 30 s of the header, and each request's remaining bytes
//! within 30 s of its first byte; each answer write may block 30 s. At most
//! 128 connections per service are served at once (more get an error
//! header).
//!
//! Idle persistent connections are not timed out: roscpp and rospy keep
//! them for as long as the client wants, and a client that trains for
//! minutes between two calls must find its connection still there (closing
//! it would bring back the very failure this module fixes). Peers that
//! vanish without closing (a crashed machine; on loopback the kernel always
//! closes) are found by TCP keepalive (first probe after 60 s idle, then the
//! kernel's interval and count), which ends their thread.
//!
//! Not bounded: rosrust's decoder preallocates variable-length arrays of
//! primitives (`float64[]` etc.) from the count on the wire. The requests
//! this package serves (gazebo_msgs, std_srvs/Empty) have none; strings are
//! decoded as they are read.

use rosrust::{RosMsg, ServicePair};
use std::collections::HashMap;
use std::io::{self, Read, Write};
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

/// Why a service could not be advertised.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    /// The name does not resolve (illegal characters, bad remapping).
    #[error("cannot resolve service name {0:?}")]
    Name(String),
    /// The listening socket could not be opened.
    #[error("cannot listen on {host}: {source}")]
    Bind { host: String, source: io::Error },
    /// The master refused or could not be reached.
    #[error("{0}")]
    Master(String),
}

/// Sizes and times a connection may take. See the module docs.
#[derive(Debug, Clone)]
pub struct Limits {
    /// Largest connection header accepted, bytes.
    pub max_header_bytes: u32,
    /// Largest request body accepted, bytes.
    pub max_request_bytes: u32,
    /// From accepting the connection to the end of the client's header.
    pub header_timeout: Duration,
    /// Non-persistent: from the header to the end of the request.
    /// Persistent: from a request's first byte to its last.
    pub request_timeout: Duration,
    /// Persistent: longest wait for the next request; `None`: for ever
    /// (roscpp's behaviour; dead peers are found by TCP keepalive).
    pub idle_timeout: Option<Duration>,
    /// Longest a single write of an answer may block.
    pub write_timeout: Duration,
    /// Connections served at once; more are refused with an error header.
    pub max_connections: usize,
    /// Idle time before the first TCP keepalive probe (`None`: no keepalive).
    pub keepalive: Option<Duration>,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            max_header_bytes: 64 * 1024,
            max_request_bytes: 8 * 1024 * 1024,
            header_timeout: Duration::from_secs(10),
            request_timeout: Duration::from_secs(30),
            idle_timeout: None,
            write_timeout: Duration::from_secs(30),
            max_connections: 128,
            keepalive: Some(Duration::from_secs(60)),
        }
    }
}

/// A service being served; dropping it unregisters the service from the
/// master and closes every connection.
pub struct ServiceServer {
    name: String,
    api: String,
    stopping: Arc<AtomicBool>,
    conns: Arc<Mutex<HashMap<u64, TcpStream>>>,
    wake: SocketAddr,
    accept: Option<JoinHandle<()>>,
    registration: Option<Registration>,
}

impl ServiceServer {
    /// Serves `service` like `rosrust::service::<T, _>(service, handler)`,
    /// but keeping persistent connections. Call after `rosrust::init`.
    pub fn new<T, F>(service: &str, handler: F) -> Result<Self, ServeError>
    where
        T: ServicePair,
        F: Fn(T::Request) -> Result<T::Response, String> + Send + Sync + 'static,
    {
        // rosrust resolves parameter and service names with the same
        // resolver (namespace, `~`, remappings); a Parameter handle is only
        // a name, it does not talk to the master.
        let name = rosrust::param(service)
            .map(|p| p.name().to_string())
            .ok_or_else(|| ServeError::Name(service.to_string()))?;
        let hostname = rosrust::hostname();
        let caller_id = rosrust::name();
        let mut server = Self::start::<T, F>(&name, &hostname, &caller_id, Limits::default(), handler)?;
        let registration = Registration {
            master_uri: rosrust::api::resolve::master(),
            caller_id,
            caller_api: rosrust::uri(),
            service: name,
            service_api: server.api.clone(),
        };
        registration.register().map_err(ServeError::Master)?;
        server.registration = Some(registration);
        Ok(server)
    }

    /// Listens and serves without talking to the master (the tests, and
    /// the first half of [`ServiceServer::new`]).
    pub fn start<T, F>(
        name: &str,
        hostname: &str,
        caller_id: &str,
        limits: Limits,
        handler: F,
    ) -> Result<Self, ServeError>
    where
        T: ServicePair,
        F: Fn(T::Request) -> Result<T::Response, String> + Send + Sync + 'static,
    {
        let bind_err = |source| ServeError::Bind { host: hostname.to_string(), source };
        let listener = TcpListener::bind(bind_address(hostname).map_err(bind_err)?).map_err(bind_err)?;
        let local = listener.local_addr().map_err(bind_err)?;
        let api = format!("rosrpc://{}:{}", hostname, local.port());
        let stopping = Arc::new(AtomicBool::new(false));
        let conns = Arc::new(Mutex::new(HashMap::new()));
        let ctx = Arc::new(Context {
            service: name.to_string(),
            caller_id: caller_id.to_string(),
            md5sum: T::md5sum(),
            msg_type: T::msg_type(),
            limits,
            handler,
            _pair: std::marker::PhantomData::<fn() -> T>,
        });
        let accept = {
            let (stopping, conns) = (Arc::clone(&stopping), Arc::clone(&conns));
            thread::Builder::new()
                .name(format!("srv {name}"))
                .spawn(move || accept_loop::<T, F>(listener, ctx, stopping, conns))
                .map_err(bind_err)?
        };
        let mut wake = local;
        if wake.ip().is_unspecified() {
            wake.set_ip(match wake {
                SocketAddr::V4(_) => std::net::Ipv4Addr::LOCALHOST.into(),
                SocketAddr::V6(_) => std::net::Ipv6Addr::LOCALHOST.into(),
            });
        }
        Ok(Self { name: name.to_string(), api, stopping, conns, wake, accept: Some(accept), registration: None })
    }

    /// The resolved service name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The advertised `rosrpc://host:port`.
    pub fn api(&self) -> &str {
        &self.api
    }

    /// Connections being served now.
    pub fn connections(&self) -> usize {
        self.conns.lock().unwrap_or_else(PoisonError::into_inner).len()
    }
}

impl Drop for ServiceServer {
    fn drop(&mut self) {
        if let Some(reg) = self.registration.take() {
            if let Err(e) = reg.unregister() {
                log::debug!("service {}: {e}", self.name);
            }
        }
        self.stopping.store(true, Ordering::SeqCst);
        // Wake the blocking accept; it sees `stopping` and returns.
        let woke = TcpStream::connect_timeout(&self.wake, Duration::from_secs(1)).is_ok();
        if let Some(t) = self.accept.take() {
            if woke {
                let _ = t.join();
            }
        }
        for (_, s) in self.conns.lock().unwrap_or_else(PoisonError::into_inner).drain() {
            let _ = s.shutdown(Shutdown::Both);
        }
    }
}

/// Where to listen for `hostname`, as rosrust does: on the address itself
/// when it is `localhost` or `127.*`, else on every interface. For
/// `localhost`, IPv4 is preferred: rospy and roscpp connect over IPv4
/// unless `ROS_IPV6` is on.
fn bind_address(hostname: &str) -> io::Result<SocketAddr> {
    if hostname == "localhost" || hostname.starts_with("127.") {
        let addrs: Vec<SocketAddr> = (hostname, 0).to_socket_addrs()?.collect();
        addrs
            .iter()
            .find(|a| a.is_ipv4())
            .or(addrs.first())
            .copied()
            .ok_or_else(|| io::Error::new(io::ErrorKind::NotFound, format!("{hostname} has no address")))
    } else {
        Ok(SocketAddr::from(([0, 0, 0, 0], 0)))
    }
}

/// What every connection of one service shares.
struct Context<T, F> {
    service: String,
    caller_id: String,
    md5sum: String,
    msg_type: String,
    limits: Limits,
    handler: F,
    _pair: std::marker::PhantomData<fn() -> T>,
}

fn accept_loop<T, F>(
    listener: TcpListener,
    ctx: Arc<Context<T, F>>,
    stopping: Arc<AtomicBool>,
    conns: Arc<Mutex<HashMap<u64, TcpStream>>>,
) where
    T: ServicePair,
    F: Fn(T::Request) -> Result<T::Response, String> + Send + Sync + 'static,
{
    let next_id = AtomicU64::new(0);
    for incoming in listener.incoming() {
        if stopping.load(Ordering::SeqCst) {
            return;
        }
        let mut stream = match incoming {
            Ok(s) => s,
            Err(e) => {
                // Out of file descriptors and the like: do not spin.
                log::warn!("service {}: accept failed: {e}", ctx.service);
                thread::sleep(Duration::from_millis(50));
                continue;
            }
        };
        let id = next_id.fetch_add(1, Ordering::Relaxed);
        {
            let mut map = conns.lock().unwrap_or_else(PoisonError::into_inner);
            if map.len() >= ctx.limits.max_connections {
                drop(map);
                let _ = stream.set_write_timeout(Some(Duration::from_secs(1)));
                let msg =
                    format!("service {}: too many connections (limit {})", ctx.service, ctx.limits.max_connections);
                log::warn!("{msg}");
                let _ = write_header(&mut stream, &[("error", &msg)]);
                continue;
            }
            match stream.try_clone() {
                Ok(clone) => map.insert(id, clone),
                Err(e) => {
                    log::warn!("service {}: {e}", ctx.service);
                    continue;
                }
            };
        }
        let (ctx2, conns2) = (Arc::clone(&ctx), Arc::clone(&conns));
        let spawned = thread::Builder::new().name(format!("srv {} #{id}", ctx.service)).spawn(move || {
            if let Err(e) = serve_connection(stream, &ctx2) {
                log::debug!("service {}: connection ended: {e}", ctx2.service);
            }
            conns2.lock().unwrap_or_else(PoisonError::into_inner).remove(&id);
        });
        if let Err(e) = spawned {
            log::warn!("service {}: cannot start a connection thread: {e}", ctx.service);
            conns.lock().unwrap_or_else(PoisonError::into_inner).remove(&id);
        }
    }
}

/// How a connection ended, for the tests.
#[derive(Debug, PartialEq, Eq)]
enum Ended {
    /// Answered a probe.
    Probe,
    /// The client closed after this many answers (or, non-persistent, we
    /// did after one).
    Answered(u64),
    /// The header was refused with this error.
    Refused(String),
}

/// Serves one connection until it ends; `Err` for I/O failures and
/// timeouts (also logged at debug level by the caller).
fn serve_connection<T, F>(mut stream: TcpStream, ctx: &Context<T, F>) -> io::Result<Ended>
where
    T: ServicePair,
    F: Fn(T::Request) -> Result<T::Response, String>,
{
    let lim = &ctx.limits;
    let _ = stream.set_nodelay(true);
    if let Some(idle) = lim.keepalive {
        let _ = socket2::SockRef::from(&stream).set_tcp_keepalive(&socket2::TcpKeepalive::new().with_time(idle));
    }
    stream.set_write_timeout(Some(lim.write_timeout))?;

    let header = match read_header(&mut stream, lim.max_header_bytes, Instant::now() + lim.header_timeout) {
        Ok(h) => h,
        Err(e) if e.kind() == io::ErrorKind::InvalidData => return refuse(&mut stream, ctx, e.to_string()),
        Err(e) => return Err(e),
    };
    if let Some(err) = check_header(&header, ctx) {
        return refuse(&mut stream, ctx, err);
    }
    let request_type = format!("{}Request", ctx.msg_type);
    let response_type = format!("{}Response", ctx.msg_type);
    write_header(
        &mut stream,
        &[
            ("callerid", &ctx.caller_id),
            ("md5sum", &ctx.md5sum),
            ("type", &ctx.msg_type),
            ("request_type", &request_type),
            ("response_type", &response_type),
        ],
    )?;
    if header.get("probe").map(String::as_str) == Some("1") {
        let _ = stream.shutdown(Shutdown::Both);
        return Ok(Ended::Probe);
    }
    let persistent = header.get("persistent").is_some_and(|v| v == "1" || v.eq_ignore_ascii_case("true"));

    let mut answered = 0u64;
    loop {
        // Wait for the first byte of the next request.
        let idle = if persistent { lim.idle_timeout } else { Some(lim.request_timeout) };
        let mut len = [0u8; 4];
        match read_exact_by(&mut stream, &mut len[..1], idle.map(|d| Instant::now() + d)) {
            Ok(()) => {}
            // Closed between two requests: the normal end of a persistent
            // connection (or a client that gave up before asking).
            Err(e) if closed(&e) => return Ok(Ended::Answered(answered)),
            Err(e) => return Err(e),
        }
        let deadline = Some(Instant::now() + lim.request_timeout);
        read_exact_by(&mut stream, &mut len[1..], deadline)?;
        let len = u32::from_le_bytes(len);
        if len > lim.max_request_bytes {
            // The rest of the stream cannot be trusted: answer and close.
            let msg = format!(
                "request of {len} bytes is over the {} byte limit of service {}",
                lim.max_request_bytes, ctx.service
            );
            log::warn!("{msg}");
            write_answer::<T::Response>(&mut stream, Err(msg))?;
            let _ = stream.shutdown(Shutdown::Both);
            return Ok(Ended::Answered(answered));
        }
        let body = read_body(&mut stream, len as usize, deadline)?;
        let answer = match T::Request::decode(&mut io::Cursor::new(&body[..])) {
            Err(e) => Err(format!("cannot parse the request: {e}")),
            Ok(req) => match catch_unwind(AssertUnwindSafe(|| (ctx.handler)(req))) {
                Ok(Ok(res)) => Ok(res),
                Ok(Err(msg)) => Err(msg),
                Err(_) => {
                    // The handler's state may be broken; tell this client
                    // and close its connection, keep serving others.
                    write_answer::<T::Response>(&mut stream, Err("service handler panicked".into()))?;
                    let _ = stream.shutdown(Shutdown::Both);
                    return Ok(Ended::Answered(answered));
                }
            },
        };
        write_answer(&mut stream, answer)?;
        answered += 1;
        if !persistent {
            // Our FIN ends rosrust's client's read-to-end.
            let _ = stream.shutdown(Shutdown::Write);
            return Ok(Ended::Answered(answered));
        }
    }
}

/// `None` if the client's header fits this service, else why not.
fn check_header<T, F>(header: &HashMap<String, String>, ctx: &Context<T, F>) -> Option<String> {
    for field in ["callerid", "service", "md5sum"] {
        if !header.contains_key(field) {
            return Some(format!("missing required '{field}' field"));
        }
    }
    let service = &header["service"];
    if *service != ctx.service {
        return Some(format!("{} is not a provider of service {service} (it serves {})", ctx.caller_id, ctx.service));
    }
    let md5 = &header["md5sum"];
    if md5 != "*" && *md5 != ctx.md5sum {
        return Some(format!(
            "request from {}: md5sums do not match: [{md5}] vs. [{}] ({})",
            header["callerid"], ctx.md5sum, ctx.msg_type
        ));
    }
    None
}

fn refuse<T, F>(stream: &mut TcpStream, ctx: &Context<T, F>, err: String) -> io::Result<Ended> {
    log::warn!("service {}: refused a connection: {err}", ctx.service);
    write_header(stream, &[("error", &err)])?;
    let _ = stream.shutdown(Shutdown::Write);
    Ok(Ended::Refused(err))
}

fn closed(e: &io::Error) -> bool {
    matches!(e.kind(), io::ErrorKind::UnexpectedEof | io::ErrorKind::ConnectionReset | io::ErrorKind::ConnectionAborted)
}

/// Fills `buf` by `deadline` (`None`: no limit). End of stream is
/// `UnexpectedEof`, the deadline `TimedOut`.
fn read_exact_by(stream: &mut TcpStream, buf: &mut [u8], deadline: Option<Instant>) -> io::Result<()> {
    let mut got = 0;
    while got < buf.len() {
        let timeout = match deadline {
            None => None,
            Some(d) => {
                let left = d.saturating_duration_since(Instant::now());
                if left.is_zero() {
                    return Err(io::Error::new(io::ErrorKind::TimedOut, "timed out"));
                }
                Some(left)
            }
        };
        stream.set_read_timeout(timeout)?;
        match stream.read(&mut buf[got..]) {
            Ok(0) => return Err(io::Error::new(io::ErrorKind::UnexpectedEof, "closed by the client")),
            Ok(n) => got += n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut) => {
                return Err(io::Error::new(io::ErrorKind::TimedOut, "timed out"))
            }
            Err(e) => return Err(e),
        }
    }
    Ok(())
}

/// Reads `len` bytes, growing the buffer as they arrive (a claimed length
/// is not allocated before the bytes are there).
fn read_body(stream: &mut TcpStream, len: usize, deadline: Option<Instant>) -> io::Result<Vec<u8>> {
    const CHUNK: usize = 64 * 1024;
    let mut body = Vec::with_capacity(len.min(CHUNK));
    while body.len() < len {
        let start = body.len();
        let n = (len - start).min(CHUNK);
        body.resize(start + n, 0);
        read_exact_by(stream, &mut body[start..], deadline)?;
    }
    Ok(body)
}

/// Reads a connection header; `InvalidData` (with a message fit for the
/// client) if it is over `max` bytes or malformed.
fn read_header(stream: &mut TcpStream, max: u32, deadline: Instant) -> io::Result<HashMap<String, String>> {
    let mut len = [0u8; 4];
    read_exact_by(stream, &mut len, Some(deadline))?;
    let len = u32::from_le_bytes(len);
    if len > max {
        return Err(io::Error::new(
            io::ErrorKind::InvalidData,
            format!("connection header of {len} bytes is over the {max} byte limit"),
        ));
    }
    let data = read_body(stream, len as usize, Some(deadline))?;
    parse_header(&data)
}

/// Parses header fields: each a 4-byte length and `key=value`.
fn parse_header(mut data: &[u8]) -> io::Result<HashMap<String, String>> {
    let bad = |m: &str| io::Error::new(io::ErrorKind::InvalidData, format!("malformed connection header: {m}"));
    let mut fields = HashMap::new();
    while !data.is_empty() {
        if data.len() < 4 {
            return Err(bad("truncated field length"));
        }
        let n = u32::from_le_bytes([data[0], data[1], data[2], data[3]]) as usize;
        data = &data[4..];
        if n > data.len() {
            return Err(bad("field longer than the header"));
        }
        let field = std::str::from_utf8(&data[..n]).map_err(|_| bad("field is not UTF-8"))?;
        data = &data[n..];
        let (k, v) = field.split_once('=').ok_or_else(|| bad("field without '='"))?;
        fields.insert(k.to_string(), v.to_string());
    }
    Ok(fields)
}

fn encode_header(fields: &[(&str, &str)]) -> Vec<u8> {
    let mut out = vec![0u8; 4];
    for (k, v) in fields {
        let n = (k.len() + 1 + v.len()) as u32;
        out.extend_from_slice(&n.to_le_bytes());
        out.extend_from_slice(k.as_bytes());
        out.push(b'=');
        out.extend_from_slice(v.as_bytes());
    }
    let total = (out.len() - 4) as u32;
    out[..4].copy_from_slice(&total.to_le_bytes());
    out
}

fn write_header(stream: &mut TcpStream, fields: &[(&str, &str)]) -> io::Result<()> {
    stream.write_all(&encode_header(fields))
}

/// Ok byte, length, response or error text, in one write.
fn write_answer<R: RosMsg>(stream: &mut TcpStream, answer: Result<R, String>) -> io::Result<()> {
    let mut buf = vec![0u8; 5];
    match answer {
        Ok(res) => {
            buf[0] = 1;
            res.encode(&mut buf)?;
        }
        Err(msg) => buf.extend_from_slice(msg.as_bytes()),
    }
    let n =
        u32::try_from(buf.len() - 5).map_err(|_| io::Error::new(io::ErrorKind::InvalidData, "answer over 4 GiB"))?;
    buf[1..5].copy_from_slice(&n.to_le_bytes());
    stream.write_all(&buf)
}

// ----- the master -----

/// Connect, read and write timeout of each master call.
const MASTER_TIMEOUT: Duration = Duration::from_secs(10);
/// Largest master answer read.
const MAX_MASTER_ANSWER: u64 = 1024 * 1024;

/// What `registerService` was called with, to undo it.
struct Registration {
    master_uri: String,
    caller_id: String,
    caller_api: String,
    service: String,
    service_api: String,
}

impl Registration {
    fn register(&self) -> Result<(), String> {
        let args = [&self.caller_id, &self.service, &self.service_api, &self.caller_api];
        master_call(&self.master_uri, "registerService", &args, MASTER_TIMEOUT)
            .map(drop)
            .map_err(|e| format!("registerService {} at {}: {e}", self.service, self.master_uri))
    }

    fn unregister(&self) -> Result<(), String> {
        let args = [&self.caller_id, &self.service, &self.service_api];
        master_call(&self.master_uri, "unregisterService", &args, Duration::from_secs(2))
            .map(drop)
            .map_err(|e| format!("unregisterService {} at {}: {e}", self.service, self.master_uri))
    }
}

/// One XML-RPC call with string arguments to the master (HTTP/1.0 POST);
/// returns the status message of a `[1, message, value]` answer.
fn master_call(uri: &str, method: &str, args: &[&String], timeout: Duration) -> Result<String, String> {
    let rest = uri.strip_prefix("http://").ok_or_else(|| format!("not an http:// URI: {uri}"))?;
    let (authority, path) = match rest.find('/') {
        Some(i) => (&rest[..i], &rest[i..]),
        None => (rest, "/"),
    };
    let addr = authority
        .to_socket_addrs()
        .map_err(|e| format!("cannot resolve {authority}: {e}"))?
        .next()
        .ok_or_else(|| format!("{authority} has no address"))?;
    let mut body = format!("<?xml version=\"1.0\"?>\n<methodCall><methodName>{method}</methodName><params>");
    for a in args {
        body.push_str(&format!("<param><value><string>{}</string></value></param>", xml_escape(a)));
    }
    body.push_str("</params></methodCall>\n");
    let request = format!(
        "POST {path} HTTP/1.0\r\nHost: {authority}\r\nUser-Agent: pro_dueling\r\nContent-Type: text/xml\r\nContent-Length: {}\r\n\r\n{body}",
        body.len()
    );
    let io = |e: io::Error| format!("{authority}: {e}");
    let mut s = TcpStream::connect_timeout(&addr, timeout).map_err(io)?;
    s.set_read_timeout(Some(timeout)).map_err(io)?;
    s.set_write_timeout(Some(timeout)).map_err(io)?;
    s.write_all(request.as_bytes()).map_err(io)?;
    // Until the server closes (HTTP/1.0), or Content-Length is reached.
    let mut answer = Vec::new();
    let mut buf = [0u8; 8192];
    loop {
        let n = match s.read(&mut buf) {
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(io(e)),
        };
        if n == 0 {
            break;
        }
        answer.extend_from_slice(&buf[..n]);
        if answer.len() as u64 > MAX_MASTER_ANSWER {
            return Err(format!("{authority}: answer over {MAX_MASTER_ANSWER} bytes"));
        }
        if http_complete(&answer) {
            break;
        }
    }
    parse_master_answer(&String::from_utf8_lossy(&answer))
}

/// Whether an HTTP answer with a Content-Length has all its body.
fn http_complete(answer: &[u8]) -> bool {
    let Some(end) = answer.windows(4).position(|w| w == b"\r\n\r\n") else {
        return false;
    };
    let head = String::from_utf8_lossy(&answer[..end]);
    head.lines()
        .filter_map(|l| l.split_once(':'))
        .find(|(k, _)| k.trim().eq_ignore_ascii_case("content-length"))
        .and_then(|(_, v)| v.trim().parse::<usize>().ok())
        .is_some_and(|len| answer.len() >= end + 4 + len)
}

fn parse_master_answer(http: &str) -> Result<String, String> {
    let (head, body) = http.split_once("\r\n\r\n").ok_or("truncated HTTP answer")?;
    let status = head.lines().next().unwrap_or_default();
    if status.split_whitespace().nth(1) != Some("200") {
        return Err(format!("HTTP answer {status:?}"));
    }
    let doc = roxmltree::Document::parse(body).map_err(|e| format!("bad XML-RPC answer: {e}"))?;
    if doc.descendants().any(|n| n.has_tag_name("fault")) {
        let fault = doc.descendants().find(|n| n.has_tag_name("string")).and_then(|n| n.text()).unwrap_or("");
        return Err(format!("XML-RPC fault: {fault}"));
    }
    // methodResponse/params/param/value/array/data/value*
    let data = doc.descendants().find(|n| n.has_tag_name("data")).ok_or("XML-RPC answer without an array")?;
    let values: Vec<_> = data.children().filter(|n| n.has_tag_name("value")).collect();
    let scalar = |i: usize| -> Option<String> {
        let v = values.get(i)?;
        match v.children().find(|n| n.is_element()) {
            Some(e) => Some(e.text().unwrap_or("").trim().to_string()),
            None => Some(v.text().unwrap_or("").to_string()),
        }
    };
    let code = scalar(0).ok_or("XML-RPC answer without a status code")?;
    let message = scalar(1).unwrap_or_default();
    if code == "1" {
        Ok(message)
    } else {
        Err(format!("the master answered {code}: {message}"))
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::super::gazebo_msgs::{GetModelState, GetModelStateReq, GetModelStateRes};
    use super::*;
    use rosrust::Message;

    const NAME: &str = "/ns/gazebo/get_model_state";

    fn handler(req: GetModelStateReq) -> Result<GetModelStateRes, String> {
        match req.model_name.as_str() {
            "fail" => Err("no such model".into()),
            "panic" => panic!("test panic"),
            _ => Ok(GetModelStateRes {
                status_message: format!("{}|{}", req.model_name, req.relative_entity_name),
                success: true,
                ..Default::default()
            }),
        }
    }

    fn ctx(limits: Limits) -> Context<GetModelState, fn(GetModelStateReq) -> Result<GetModelStateRes, String>> {
        Context {
            service: NAME.into(),
            caller_id: "/ns/sim_node".into(),
            md5sum: GetModelState::md5sum(),
            msg_type: GetModelState::msg_type(),
            limits,
            handler,
            _pair: std::marker::PhantomData,
        }
    }

    /// A connected pair: the client end, and the server end being served
    /// by `serve_connection` in a thread whose result the handle returns.
    fn pair(limits: Limits) -> (TcpStream, JoinHandle<io::Result<Ended>>) {
        let l = TcpListener::bind("127.0.0.1:0").unwrap();
        let client = TcpStream::connect(l.local_addr().unwrap()).unwrap();
        let (server, _) = l.accept().unwrap();
        client.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let t = thread::spawn(move || serve_connection(server, &ctx(limits)));
        (client, t)
    }

    fn client_header(extra: &[(&str, &str)]) -> Vec<u8> {
        let md5 = GetModelState::md5sum();
        let mut f: Vec<(&str, &str)> = vec![("callerid", "/test"), ("service", NAME), ("md5sum", &md5)];
        f.extend_from_slice(extra);
        // Later fields replace earlier ones when parsed.
        encode_header(&f)
    }

    fn read_reply_header(s: &mut TcpStream) -> HashMap<String, String> {
        let mut len = [0u8; 4];
        s.read_exact(&mut len).unwrap();
        let mut data = vec![0u8; u32::from_le_bytes(len) as usize];
        s.read_exact(&mut data).unwrap();
        parse_header(&data).unwrap()
    }

    fn request(s: &mut TcpStream, model: &str, rel: &str) {
        let req = GetModelStateReq { model_name: model.into(), relative_entity_name: rel.into() };
        s.write_all(&req.encode_vec().unwrap()).unwrap();
    }

    /// Reads one answer: `Ok(response)` or `Err(error text)`.
    fn answer(s: &mut TcpStream) -> Result<GetModelStateRes, String> {
        let mut ok = [0u8; 5];
        s.read_exact(&mut ok).unwrap();
        let mut data = vec![0u8; u32::from_le_bytes([ok[1], ok[2], ok[3], ok[4]]) as usize];
        s.read_exact(&mut data).unwrap();
        if ok[0] == 1 {
            Ok(GetModelStateRes::decode(&mut io::Cursor::new(data)).unwrap())
        } else {
            Err(String::from_utf8(data).unwrap())
        }
    }

    fn at_eof(s: &mut TcpStream) -> bool {
        let mut b = [0u8; 1];
        matches!(s.read(&mut b), Ok(0))
    }

    #[test]
    fn persistent_connection_answers_until_the_client_closes() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        let h = read_reply_header(&mut c);
        assert_eq!(h["callerid"], "/ns/sim_node");
        assert_eq!(h["md5sum"], GetModelState::md5sum());
        assert_eq!(h["type"], "gazebo_msgs/GetModelState");
        assert_eq!(h["request_type"], "gazebo_msgs/GetModelStateRequest");
        assert_eq!(h["response_type"], "gazebo_msgs/GetModelStateResponse");
        for i in 0..5 {
            request(&mut c, &format!("m{i}"), "world");
            assert_eq!(answer(&mut c).unwrap().status_message, format!("m{i}|world"));
        }
        // The handler's Err travels as ok byte 0 and keeps the connection.
        request(&mut c, "fail", "");
        assert_eq!(answer(&mut c).unwrap_err(), "no such model");
        request(&mut c, "again", "x");
        assert_eq!(answer(&mut c).unwrap().status_message, "again|x");
        drop(c);
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(7));
    }

    #[test]
    fn persistent_true_is_accepted_as_rospy_does() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("persistent", "True")])).unwrap();
        read_reply_header(&mut c);
        for _ in 0..2 {
            request(&mut c, "a", "b");
            assert!(answer(&mut c).is_ok());
        }
        drop(c);
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(2));
    }

    #[test]
    fn non_persistent_connection_closes_after_one_answer() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[])).unwrap();
        read_reply_header(&mut c);
        request(&mut c, "a", "b");
        assert_eq!(answer(&mut c).unwrap().status_message, "a|b");
        assert!(at_eof(&mut c), "the server must close after one answer");
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(1));
    }

    #[test]
    fn probe_gets_the_header_and_is_closed() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("probe", "1"), ("md5sum", "*")])).unwrap();
        let h = read_reply_header(&mut c);
        assert_eq!(h["type"], "gazebo_msgs/GetModelState");
        assert!(!h.contains_key("error"));
        assert!(at_eof(&mut c));
        assert_eq!(t.join().unwrap().unwrap(), Ended::Probe);
    }

    #[test]
    fn wildcard_md5sum_is_served() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("md5sum", "*")])).unwrap();
        assert!(!read_reply_header(&mut c).contains_key("error"));
        request(&mut c, "a", "b");
        assert!(answer(&mut c).is_ok());
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(1));
    }

    #[test]
    fn md5sum_mismatch_is_refused_with_an_error_header() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("md5sum", "af0f702011820738976b120226dc9d96")])).unwrap();
        let h = read_reply_header(&mut c);
        assert_eq!(h.len(), 1);
        assert!(h["error"].contains("md5sums do not match"), "{h:?}");
        assert!(at_eof(&mut c));
        assert!(matches!(t.join().unwrap().unwrap(), Ended::Refused(_)));
    }

    #[test]
    fn wrong_service_and_missing_fields_are_refused() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("service", "/gazebo/get_model_state")])).unwrap();
        let h = read_reply_header(&mut c);
        assert!(h["error"].contains("not a provider of service /gazebo/get_model_state"), "{h:?}");
        assert!(matches!(t.join().unwrap().unwrap(), Ended::Refused(_)));

        let (mut c, t) = pair(Limits::default());
        c.write_all(&encode_header(&[("service", NAME), ("md5sum", "*")])).unwrap();
        assert!(read_reply_header(&mut c)["error"].contains("'callerid'"));
        assert!(matches!(t.join().unwrap().unwrap(), Ended::Refused(_)));
    }

    #[test]
    fn oversize_header_is_refused_unread() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&(1u32 << 30).to_le_bytes()).unwrap();
        let h = read_reply_header(&mut c);
        assert!(h["error"].contains("1073741824 bytes is over the 65536 byte limit"), "{h:?}");
        assert!(matches!(t.join().unwrap().unwrap(), Ended::Refused(_)));
    }

    #[test]
    fn malformed_header_is_refused() {
        let (mut c, t) = pair(Limits::default());
        // One field claiming 100 bytes in a 10-byte header.
        let mut h = 10u32.to_le_bytes().to_vec();
        h.extend_from_slice(&100u32.to_le_bytes());
        h.extend_from_slice(b"abcdef");
        c.write_all(&h).unwrap();
        assert!(read_reply_header(&mut c)["error"].contains("malformed"));
        assert!(matches!(t.join().unwrap().unwrap(), Ended::Refused(_)));
    }

    #[test]
    fn oversize_request_is_answered_with_an_error_and_closed() {
        let limits = Limits { max_request_bytes: 1000, ..Limits::default() };
        let (mut c, t) = pair(limits);
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut c);
        request(&mut c, "small", "");
        assert!(answer(&mut c).is_ok());
        c.write_all(&5_000_000u32.to_le_bytes()).unwrap();
        let e = answer(&mut c).unwrap_err();
        assert!(e.contains("5000000 bytes is over the 1000 byte limit"), "{e}");
        assert!(at_eof(&mut c));
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(1));
    }

    #[test]
    fn silent_clients_time_out() {
        let limits = Limits {
            header_timeout: Duration::from_millis(200),
            request_timeout: Duration::from_millis(200),
            ..Limits::default()
        };
        // No header at all.
        let (c, t) = pair(limits.clone());
        assert_eq!(t.join().unwrap().unwrap_err().kind(), io::ErrorKind::TimedOut);
        drop(c);
        // Half a request on a persistent connection.
        let (mut c, t) = pair(limits.clone());
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut c);
        c.write_all(&[40, 0]).unwrap();
        assert_eq!(t.join().unwrap().unwrap_err().kind(), io::ErrorKind::TimedOut);
        // Non-persistent: header, then nothing.
        let (mut c, t) = pair(limits);
        c.write_all(&client_header(&[])).unwrap();
        read_reply_header(&mut c);
        assert_eq!(t.join().unwrap().unwrap_err().kind(), io::ErrorKind::TimedOut);
    }

    #[test]
    fn idle_persistent_connection_stays_open() {
        let limits = Limits { request_timeout: Duration::from_millis(100), ..Limits::default() };
        let (mut c, t) = pair(limits);
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut c);
        thread::sleep(Duration::from_millis(400));
        request(&mut c, "late", "");
        assert_eq!(answer(&mut c).unwrap().status_message, "late|");
        drop(c);
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(1));
    }

    #[test]
    fn garbage_request_is_an_error_answer() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut c);
        // A string claiming 1000 bytes in a 6-byte body.
        let mut body = 6u32.to_le_bytes().to_vec();
        body.extend_from_slice(&1000u32.to_le_bytes());
        body.extend_from_slice(b"ab");
        c.write_all(&body).unwrap();
        assert!(answer(&mut c).unwrap_err().contains("cannot parse the request"));
        // Framing was intact: the connection goes on.
        request(&mut c, "ok", "");
        assert!(answer(&mut c).is_ok());
        drop(c);
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(2));
    }

    #[test]
    fn handler_panic_is_reported_and_the_connection_closed() {
        let (mut c, t) = pair(Limits::default());
        c.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut c);
        request(&mut c, "panic", "");
        assert_eq!(answer(&mut c).unwrap_err(), "service handler panicked");
        assert!(at_eof(&mut c));
        assert_eq!(t.join().unwrap().unwrap(), Ended::Answered(0));
    }

    #[test]
    fn server_serves_many_clients_and_closes_them_on_drop() {
        let server =
            ServiceServer::start::<GetModelState, _>(NAME, "127.0.0.1", "/ns/sim_node", Limits::default(), handler)
                .unwrap();
        let port: u16 = server.api().rsplit(':').next().unwrap().parse().unwrap();
        assert_eq!(server.api(), format!("rosrpc://127.0.0.1:{port}"));
        let connect = || {
            let mut c = TcpStream::connect(("127.0.0.1", port)).unwrap();
            c.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
            c.write_all(&client_header(&[("persistent", "1")])).unwrap();
            read_reply_header(&mut c);
            c
        };
        let mut a = connect();
        let mut b = connect();
        for i in 0..3 {
            request(&mut a, "a", &i.to_string());
            request(&mut b, "b", &i.to_string());
            assert_eq!(answer(&mut b).unwrap().status_message, format!("b|{i}"));
            assert_eq!(answer(&mut a).unwrap().status_message, format!("a|{i}"));
        }
        assert_eq!(server.connections(), 2);
        drop(server);
        assert!(at_eof(&mut a) && at_eof(&mut b), "drop closes the connections");
        assert!(TcpStream::connect(("127.0.0.1", port)).is_err(), "drop stops listening");
    }

    #[test]
    fn connection_cap_refuses_extra_clients() {
        let limits = Limits { max_connections: 1, ..Limits::default() };
        let server = ServiceServer::start::<GetModelState, _>(NAME, "127.0.0.1", "/n", limits, handler).unwrap();
        let port: u16 = server.api().rsplit(':').next().unwrap().parse().unwrap();
        let mut a = TcpStream::connect(("127.0.0.1", port)).unwrap();
        a.write_all(&client_header(&[("persistent", "1")])).unwrap();
        read_reply_header(&mut a);
        let mut b = TcpStream::connect(("127.0.0.1", port)).unwrap();
        b.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        assert!(read_reply_header(&mut b)["error"].contains("too many connections"));
        drop(a);
    }

    #[test]
    fn bind_address_follows_rosrust() {
        assert!(bind_address("localhost").unwrap().ip().is_loopback());
        assert_eq!(bind_address("127.0.0.5").unwrap().ip().to_string(), "127.0.0.5");
        assert!(bind_address("robot.example").unwrap().ip().is_unspecified());
        assert!(bind_address("10.0.0.2").unwrap().ip().is_unspecified());
    }

    #[test]
    fn header_round_trip() {
        let h = encode_header(&[("a", "1"), ("b", "x=y"), ("empty", "")]);
        let f = parse_header(&h[4..]).unwrap();
        assert_eq!(f["a"], "1");
        assert_eq!(f["b"], "x=y");
        assert_eq!(f["empty"], "");
        assert!(parse_header(b"\x03\0\0\0abc").is_err(), "no '='");
        assert!(parse_header(b"\x01\0").is_err(), "truncated");
    }

    #[test]
    fn master_answers_are_parsed() {
        let ok = "HTTP/1.0 200 OK\r\nContent-Type: text/xml\r\n\r\n<?xml version='1.0'?>\n<methodResponse>\n<params>\n<param>\n<value><array><data>\n<value><int>1</int></value>\n<value><string>Registered [/sim] as provider of [/gazebo/x]</string></value>\n<value><int>1</int></value>\n</data></array></value>\n</param>\n</params>\n</methodResponse>\n";
        assert_eq!(parse_master_answer(ok).unwrap(), "Registered [/sim] as provider of [/gazebo/x]");
        let refused = "HTTP/1.0 200 OK\r\n\r\n<methodResponse><params><param><value><array><data><value><i4>-1</i4></value><value>caller_api must be a URI</value><value><int>0</int></value></data></array></value></param></params></methodResponse>";
        let e = parse_master_answer(refused).unwrap_err();
        assert_eq!(e, "the master answered -1: caller_api must be a URI");
        assert!(http_complete(b"HTTP/1.0 200 OK\r\nContent-Length: 2\r\n\r\nab"));
        assert!(!http_complete(b"HTTP/1.0 200 OK\r\nContent-Length: 3\r\n\r\nab"));
        assert!(!http_complete(b"HTTP/1.0 200 OK\r\n\r\nab"));
        let fault = "HTTP/1.0 200 OK\r\n\r\n<?xml version='1.0'?><methodResponse><fault><value><struct><member><name>faultString</name><value><string>boom</string></value></member></struct></value></fault></methodResponse>";
        assert!(parse_master_answer(fault).unwrap_err().contains("boom"));
        assert!(parse_master_answer("HTTP/1.0 500 Oops\r\n\r\n").is_err());
        assert_eq!(xml_escape("a<&>b"), "a&lt;&amp;&gt;b");
    }

    /// A fake master on a socket: checks the XML-RPC request we send.
    #[test]
    fn master_call_speaks_xml_rpc() {
        let l = TcpListener::bind("127.0.0.1:0").unwrap();
        let uri = format!("http://127.0.0.1:{}/", l.local_addr().unwrap().port());
        let t = thread::spawn(move || {
            let (mut s, _) = l.accept().unwrap();
            let mut req = Vec::new();
            let mut buf = [0u8; 4096];
            while !String::from_utf8_lossy(&req).contains("</methodCall>") {
                let n = s.read(&mut buf).unwrap();
                assert!(n > 0);
                req.extend_from_slice(&buf[..n]);
            }
            let answer = "<?xml version='1.0'?><methodResponse><params><param><value><array><data><value><int>1</int></value><value><string>ok</string></value><value><int>1</int></value></data></array></value></param></params></methodResponse>";
            write!(s, "HTTP/1.0 200 OK\r\nContent-Length: {}\r\n\r\n{answer}", answer.len()).unwrap();
            String::from_utf8(req).unwrap()
        });
        let reg = Registration {
            master_uri: uri,
            caller_id: "/sim<&>".into(),
            caller_api: "http://localhost:1234/".into(),
            service: "/gazebo/x".into(),
            service_api: "rosrpc://localhost:5678".into(),
        };
        reg.register().unwrap();
        let req = t.join().unwrap();
        assert!(req.starts_with("POST / HTTP/1.0\r\n"), "{req}");
        assert!(req.contains("<methodName>registerService</methodName>"));
        let strings: Vec<&str> = req.split("<string>").skip(1).map(|s| s.split("</string>").next().unwrap()).collect();
        assert_eq!(strings, ["/sim&lt;&amp;&gt;", "/gazebo/x", "rosrpc://localhost:5678", "http://localhost:1234/"]);
        // No master: a clear error, quickly.
        let gone = Registration { master_uri: "http://127.0.0.1:1/".into(), ..reg };
        assert!(gone.unregister().unwrap_err().contains("unregisterService /gazebo/x"));
    }
}
