//! A TCPROS service client in which every step has a deadline.
//!
//! rosrust 0.9.12's `Client::req` connects up to 15 times, sleeping 1, 2, 4,
//! ... 16384 ms between attempts (32.8 s in all), without looking at
//! `rosrust::is_ok()`; once connected it waits for the answer with no
//! timeout. Its `wait_for_service` asks the master, and resolves the
//! service's host name, with no timeout either. So one service that cannot
//! be reached costs a caller 33 s: a trainer whose simulator had gone sat in
//! that loop for up to 33 s after a Ctrl-C (roslaunch escalated to SIGTERM
//! and SIGKILL; `tests/supervisor.sh` caught it), and a trainer that lost
//! its first connection lost the same 33 s before its first episode.
//!
//! [`ServiceTarget::call`] and [`ServiceTarget::probe`] bound each attempt
//! to reach the service (the master's `lookupService`, resolving the host,
//! connecting, the connection header) by [`CallOptions::attempt_timeout`],
//! warn naming the service while attempts fail, try again (the URI is looked
//! up anew each time, so a restarted server is found) until
//! [`CallOptions::give_up_after`], and stop as soon as `keep_going` says so
//! (the nodes pass `rosrust::is_ok`). A request is sent once: after it has
//! been written the call waits for the answer (until `give_up_after`) but
//! never sends it again, since the server may already have acted on it.

use crate::master_client::lookup_service;
use super::service_server::wire::{encode_header, parse_header};
use rosrust::{RosMsg, ServicePair};
use std::collections::HashMap;
use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Largest connection header accepted from a server, bytes.
const MAX_HEADER_BYTES: u32 = 64 * 1024;
/// Largest answer accepted, bytes.
const MAX_ANSWER_BYTES: u32 = 64 * 1024 * 1024;
/// How often a blocked read looks at `keep_going`.
const POLL: Duration = Duration::from_millis(100);

/// How long a call may take.
#[derive(Debug, Clone, PartialEq)]
pub struct CallOptions {
    /// Longest one attempt to reach the service may take: master lookup,
    /// name resolution, connect and connection header (default: 2 s).
    pub attempt_timeout: Duration,
    /// Longest the whole call may take, retries and the answer included
    /// (default: 30 s).
    pub give_up_after: Duration,
    /// Warn (naming the service and why) while attempts fail, at most once
    /// per this interval; `None`: silent (default: `Some(2 s)`).
    pub warn_every: Option<Duration>,
}

impl Default for CallOptions {
    fn default() -> Self {
        Self {
            attempt_timeout: Duration::from_secs(2),
            give_up_after: Duration::from_secs(30),
            warn_every: Some(Duration::from_secs(2)),
        }
    }
}

/// Why a call failed. Each variant names the service.
#[derive(Debug, thiserror::Error)]
pub enum CallError {
    /// The name does not resolve (illegal characters, bad remapping).
    #[error("cannot resolve service name {0:?}")]
    Name(String),
    /// No attempt reached the service, or no answer came, in time.
    #[error("service {service}: no answer within {waited_s:.1} s ({last})")]
    Timeout { service: String, waited_s: f64, last: String },
    /// The server answered with its error text (the handler failed).
    #[error("service {service} refused the request: {message}")]
    Refused { service: String, message: String },
    /// The server refused the connection header (wrong type or md5sum), or
    /// its answer could not be read or decoded.
    #[error("service {service}: {reason}")]
    Failed { service: String, reason: String },
    /// `keep_going` returned `false` (ROS is shutting down).
    #[error("service {service}: ROS is shutting down")]
    Stopped { service: String },
}

/// A service and who calls it: the resolved name, the caller id sent in
/// the connection header and the master to ask for the service's URI.
#[derive(Debug, Clone, PartialEq)]
pub struct ServiceTarget {
    service: String,
    caller_id: String,
    master_uri: String,
}

/// One attempt's failure: try again, or give up at once.
enum Attempt {
    Retry(String),
    Fatal(CallError),
}

/// How a read with a deadline ended.
enum Wait {
    Timeout,
    Stopped,
    Io(io::Error),
}

impl ServiceTarget {
    /// `service` resolved as rosrust resolves it (namespace, `~`,
    /// remappings), called as this node. Call after `rosrust::init`.
    pub fn new(service: &str) -> Result<Self, CallError> {
        // rosrust resolves parameter and service names with the same
        // resolver; a Parameter handle is only a name.
        let name = rosrust::param(service)
            .map(|p| p.name().to_string())
            .ok_or_else(|| CallError::Name(service.to_string()))?;
        Ok(Self::with(&name, &rosrust::name(), &rosrust::api::resolve::master()))
    }

    /// A target without rosrust: an already resolved name (the tests).
    pub fn with(service: &str, caller_id: &str, master_uri: &str) -> Self {
        Self { service: service.into(), caller_id: caller_id.into(), master_uri: master_uri.into() }
    }

    /// The resolved service name.
    pub fn name(&self) -> &str {
        &self.service
    }

    /// Calls the service: `Ok` with its response, [`CallError::Refused`]
    /// with the handler's error text, or another error naming the service.
    pub fn call<T: ServicePair>(
        &self,
        req: &T::Request,
        opts: &CallOptions,
        keep_going: &dyn Fn() -> bool,
    ) -> Result<T::Response, CallError> {
        let t0 = Instant::now();
        let deadline = t0 + opts.give_up_after;
        let (md5sum, msg_type) = (T::md5sum(), T::msg_type());
        let mut stream = self.reach(&md5sum, &msg_type, false, opts, t0, keep_going)?;
        let body = req.encode_vec().map_err(|e| self.failed(format!("cannot encode the request: {e}")))?;
        let left = deadline.saturating_duration_since(Instant::now()).max(Duration::from_millis(1));
        stream
            .set_write_timeout(Some(left))
            .and_then(|()| stream.write_all(&body))
            .map_err(|e| self.failed(format!("cannot send the request: {e}")))?;
        // Ok byte and length, then the response or the error text.
        let mut head = [0u8; 5];
        self.read_answer(&mut stream, &mut head, deadline, t0, keep_going)?;
        let len = u32::from_le_bytes([head[1], head[2], head[3], head[4]]);
        if len > MAX_ANSWER_BYTES {
            return Err(self.failed(format!("answer of {len} bytes is over the {MAX_ANSWER_BYTES} byte limit")));
        }
        let mut data = vec![0u8; len as usize];
        self.read_answer(&mut stream, &mut data, deadline, t0, keep_going)?;
        if head[0] == 0 {
            return Err(CallError::Refused {
                service: self.service.clone(),
                // One bounded line, whatever the server sent.
                message: crate::input_file::clip(&String::from_utf8_lossy(&data).replace(['\n', '\r'], " "), 300),
            });
        }
        T::Response::decode(&mut io::Cursor::new(data))
            .map_err(|e| self.failed(format!("cannot decode the answer as {msg_type}Response: {e}")))
    }

    /// Waits until the service answers a probe (the header exchange that
    /// `rosservice info` and rosrust's `wait_for_service` do).
    pub fn probe(&self, opts: &CallOptions, keep_going: &dyn Fn() -> bool) -> Result<(), CallError> {
        self.reach("*", "*", true, opts, Instant::now(), keep_going).map(drop)
    }

    /// Attempts to connect until one exchanges headers, each bounded by
    /// `attempt_timeout`, all by `give_up_after` from `t0`.
    fn reach(
        &self,
        md5sum: &str,
        msg_type: &str,
        probe: bool,
        opts: &CallOptions,
        t0: Instant,
        keep_going: &dyn Fn() -> bool,
    ) -> Result<TcpStream, CallError> {
        let deadline = t0 + opts.give_up_after;
        let mut pause = Duration::from_millis(20);
        let mut warned: Option<Instant> = None;
        loop {
            if !keep_going() {
                return Err(self.stopped());
            }
            let now = Instant::now();
            let left = deadline.saturating_duration_since(now);
            let why = if left.is_zero() {
                "no attempt made".to_string()
            } else {
                match self.attempt(md5sum, msg_type, probe, left.min(opts.attempt_timeout), keep_going) {
                    Ok(stream) => return Ok(stream),
                    Err(Attempt::Fatal(e)) => return Err(e),
                    Err(Attempt::Retry(why)) => why,
                }
            };
            let waited = t0.elapsed();
            if Instant::now() + pause >= deadline {
                return Err(CallError::Timeout {
                    service: self.service.clone(),
                    waited_s: waited.as_secs_f64(),
                    last: why,
                });
            }
            if let Some(every) = opts.warn_every {
                if warned.is_none_or(|w| w.elapsed() >= every) {
                    log::warn!(
                        "service {}: {} ({:.1} s so far; trying again until {:.0} s)",
                        self.service,
                        why,
                        waited.as_secs_f64(),
                        opts.give_up_after.as_secs_f64()
                    );
                    warned = Some(Instant::now());
                }
            }
            std::thread::sleep(pause);
            // Soon after a refusal (a server that is starting), then every
            // 100 ms, as rosrust's wait_for_service polls.
            pause = (pause * 2).min(Duration::from_millis(100));
        }
    }

    /// One attempt: look the URI up, resolve, connect, exchange headers.
    fn attempt(
        &self,
        md5sum: &str,
        msg_type: &str,
        probe: bool,
        timeout: Duration,
        keep_going: &dyn Fn() -> bool,
    ) -> Result<TcpStream, Attempt> {
        let deadline = Instant::now() + timeout;
        let left = || deadline.saturating_duration_since(Instant::now()).max(Duration::from_millis(1));
        let uri = lookup_service(&self.master_uri, &self.caller_id, &self.service, left())
            .map_err(|e| Attempt::Retry(format!("lookupService at {}: {e}", self.master_uri)))?;
        let authority = uri
            .strip_prefix("rosrpc://")
            .map(|a| a.trim_end_matches('/'))
            .ok_or_else(|| Attempt::Retry(format!("the master gave {uri:?}, not a rosrpc:// URI")))?;
        let addrs = resolve(authority, left()).map_err(Attempt::Retry)?;
        let mut last = format!("{authority} has no address");
        let mut stream = None;
        for addr in addrs {
            match TcpStream::connect_timeout(&addr, left()) {
                Ok(s) => {
                    stream = Some(s);
                    break;
                }
                Err(e) => last = format!("cannot connect to {uri} ({addr}): {e}"),
            }
        }
        let mut stream = stream.ok_or(Attempt::Retry(last))?;
        let _ = stream.set_nodelay(true);
        let mut fields = vec![
            ("callerid", self.caller_id.as_str()),
            ("service", self.service.as_str()),
            ("md5sum", md5sum),
            ("type", msg_type),
        ];
        if probe {
            fields.push(("probe", "1"));
        }
        stream
            .set_write_timeout(Some(left()))
            .and_then(|()| stream.write_all(&encode_header(&fields)))
            .map_err(|e| Attempt::Retry(format!("{uri}: cannot send the connection header: {e}")))?;
        let header = self.read_header(&mut stream, deadline, keep_going).map_err(|w| match w {
            Wait::Stopped => Attempt::Fatal(self.stopped()),
            Wait::Timeout => Attempt::Retry(format!(
                "{uri} accepted the connection but sent no connection header within {:.1} s",
                timeout.as_secs_f64()
            )),
            Wait::Io(e) => Attempt::Retry(format!("{uri}: no connection header: {e}")),
        })?;
        if let Some(error) = header.get("error") {
            return Err(Attempt::Fatal(self.failed(format!("{uri} refused the connection: {error}"))));
        }
        Ok(stream)
    }

    fn read_header(
        &self,
        stream: &mut TcpStream,
        deadline: Instant,
        keep_going: &dyn Fn() -> bool,
    ) -> Result<HashMap<String, String>, Wait> {
        let mut len = [0u8; 4];
        read_until(stream, &mut len, deadline, keep_going)?;
        let len = u32::from_le_bytes(len);
        if len > MAX_HEADER_BYTES {
            return Err(Wait::Io(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("connection header of {len} bytes is over the {MAX_HEADER_BYTES} byte limit"),
            )));
        }
        let mut data = vec![0u8; len as usize];
        read_until(stream, &mut data, deadline, keep_going)?;
        parse_header(&data).map_err(Wait::Io)
    }

    fn read_answer(
        &self,
        stream: &mut TcpStream,
        buf: &mut [u8],
        deadline: Instant,
        t0: Instant,
        keep_going: &dyn Fn() -> bool,
    ) -> Result<(), CallError> {
        read_until(stream, buf, deadline, keep_going).map_err(|w| match w {
            Wait::Stopped => self.stopped(),
            Wait::Timeout => CallError::Timeout {
                service: self.service.clone(),
                waited_s: t0.elapsed().as_secs_f64(),
                last: "the request was sent, no answer came".into(),
            },
            Wait::Io(e) => self.failed(format!("no answer: {e}")),
        })
    }

    fn failed(&self, reason: String) -> CallError {
        CallError::Failed { service: self.service.clone(), reason }
    }

    fn stopped(&self) -> CallError {
        CallError::Stopped { service: self.service.clone() }
    }
}

/// Fills `buf` by `deadline`, looking at `keep_going` every [`POLL`].
fn read_until(stream: &mut TcpStream, buf: &mut [u8], deadline: Instant, keep_going: &dyn Fn() -> bool) -> Result<(), Wait> {
    let mut got = 0;
    while got < buf.len() {
        if !keep_going() {
            return Err(Wait::Stopped);
        }
        let left = deadline.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return Err(Wait::Timeout);
        }
        stream.set_read_timeout(Some(left.min(POLL))).map_err(Wait::Io)?;
        match stream.read(&mut buf[got..]) {
            Ok(0) => {
                return Err(Wait::Io(io::Error::new(io::ErrorKind::UnexpectedEof, "the server closed the connection")))
            }
            Ok(n) => got += n,
            Err(e) if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut | io::ErrorKind::Interrupted) => {}
            Err(e) => return Err(Wait::Io(e)),
        }
    }
    Ok(())
}

/// The addresses of `host:port`, within `timeout`. The system resolver has
/// no timeout of its own (a name it must ask DNS for can take many
/// seconds), so it runs on a thread of its own, left behind when it is late.
pub(crate) fn resolve(authority: &str, timeout: Duration) -> Result<Vec<SocketAddr>, String> {
    if let Ok(addr) = authority.parse::<SocketAddr>() {
        return Ok(vec![addr]);
    }
    let (tx, rx) = mpsc::channel();
    let name = authority.to_string();
    std::thread::Builder::new()
        .name("resolve".into())
        .spawn(move || {
            let _ = tx.send(name.to_socket_addrs().map(Vec::from_iter));
        })
        .map_err(|e| format!("cannot resolve {authority}: {e}"))?;
    match rx.recv_timeout(timeout) {
        Ok(Ok(addrs)) if !addrs.is_empty() => Ok(addrs),
        Ok(Ok(_)) => Err(format!("{authority} has no address")),
        Ok(Err(e)) => Err(format!("cannot resolve {authority}: {e}")),
        Err(_) => Err(format!("resolving {authority} took over {:.1} s", timeout.as_secs_f64())),
    }
}

#[cfg(test)]
mod tests {
    use super::super::gazebo_msgs::{GetModelState, GetModelStateReq, GetModelStateRes};
    use super::super::service_server::{Limits, ServiceServer};
    use super::*;
    use std::net::TcpListener;
    use std::sync::{Arc, Mutex};

    const NAME: &str = "/gazebo/get_model_state";

    fn handler(req: GetModelStateReq) -> Result<GetModelStateRes, String> {
        match req.model_name.as_str() {
            "fail" => Err("no such model".into()),
            "long" => Err("line\n".repeat(10_000)),
            m => Ok(GetModelStateRes { status_message: format!("state of {m}"), success: true, ..Default::default() }),
        }
    }

    fn server() -> ServiceServer {
        ServiceServer::start::<GetModelState, _>(NAME, "127.0.0.1", "/sim", Limits::default(), handler).unwrap()
    }

    /// A fake ROS master answering `lookupService` with `uris` in turn (the
    /// last one from then on); returns its URI and the lookups counted.
    fn master(uris: Vec<String>) -> (String, Arc<Mutex<usize>>) {
        let l = TcpListener::bind("127.0.0.1:0").unwrap();
        let uri = format!("http://127.0.0.1:{}/", l.local_addr().unwrap().port());
        let count = Arc::new(Mutex::new(0));
        let c = Arc::clone(&count);
        std::thread::spawn(move || {
            for s in l.incoming() {
                let Ok(mut s) = s else { continue };
                let mut req = Vec::new();
                let mut buf = [0u8; 4096];
                while !String::from_utf8_lossy(&req).contains("</methodCall>") {
                    match s.read(&mut buf) {
                        Ok(0) | Err(_) => break,
                        Ok(n) => req.extend_from_slice(&buf[..n]),
                    }
                }
                let n = {
                    let mut n = c.lock().unwrap();
                    *n += 1;
                    *n
                };
                let answer = format!(
                    "<?xml version='1.0'?><methodResponse><params><param><value><array><data><value><int>1</int></value><value><string>rosrpc URI</string></value><value><string>{}</string></value></data></array></value></param></params></methodResponse>",
                    uris[(n - 1).min(uris.len() - 1)]
                );
                let _ = write!(s, "HTTP/1.0 200 OK\r\nContent-Length: {}\r\n\r\n{answer}", answer.len());
            }
        });
        (uri, count)
    }

    /// A port nothing listens on (connections are refused).
    fn closed_port() -> u16 {
        TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
    }

    fn opts(attempt_s: f64, give_up_s: f64) -> CallOptions {
        CallOptions {
            attempt_timeout: Duration::from_secs_f64(attempt_s),
            give_up_after: Duration::from_secs_f64(give_up_s),
            warn_every: None,
        }
    }

    fn req(model: &str) -> GetModelStateReq {
        GetModelStateReq { model_name: model.into(), relative_entity_name: String::new() }
    }

    #[test]
    fn a_call_is_answered_and_a_refusal_names_the_service() {
        let s = server();
        let (m, _) = master(vec![s.api().to_string()]);
        let t = ServiceTarget::with(NAME, "/trainer", &m);
        let res = t.call::<GetModelState>(&req("robot"), &opts(1.0, 5.0), &|| true).unwrap();
        assert_eq!(res.status_message, "state of robot");
        t.probe(&opts(1.0, 5.0), &|| true).unwrap();
        let e = t.call::<GetModelState>(&req("fail"), &opts(1.0, 5.0), &|| true).unwrap_err();
        assert!(matches!(&e, CallError::Refused { message, .. } if message == "no such model"), "{e}");
        assert!(e.to_string().contains(NAME), "{e}");
        // A server's error text is logged as one bounded line.
        let e = t.call::<GetModelState>(&req("long"), &opts(1.0, 5.0), &|| true).unwrap_err().to_string();
        assert!(!e.contains('\n') && e.len() < 450 && e.contains("(50000 characters)"), "{} bytes: {e:.80}", e.len());
    }

    /// rosrust's client would retry this for 32.8 s; ours gives up when told.
    #[test]
    fn an_unreachable_service_gives_up_on_time() {
        let (m, lookups) = master(vec![format!("rosrpc://127.0.0.1:{}", closed_port())]);
        let t = ServiceTarget::with(NAME, "/trainer", &m);
        let t0 = Instant::now();
        let e = t.call::<GetModelState>(&req("robot"), &opts(0.5, 1.5), &|| true).unwrap_err();
        assert!(t0.elapsed() < Duration::from_millis(2500), "took {:?}", t0.elapsed());
        match &e {
            CallError::Timeout { service, last, .. } => {
                assert_eq!(service, NAME);
                assert!(last.contains("cannot connect"), "{last}");
            }
            e => panic!("not a timeout: {e}"),
        }
        // Each attempt looks the URI up again (a restarted server has a new one).
        assert!(*lookups.lock().unwrap() >= 3);
        // No master at all: the same, naming the lookup.
        let t = ServiceTarget::with(NAME, "/trainer", &format!("http://127.0.0.1:{}/", closed_port()));
        let e = t.probe(&opts(0.3, 0.8), &|| true).unwrap_err();
        assert!(matches!(&e, CallError::Timeout { last, .. } if last.contains("lookupService")), "{e}");
    }

    /// A server that accepts connections but never answers (rosrust's client
    /// waits for its header for ever): the attempt times out, and the next
    /// lookup finds the working server.
    #[test]
    fn a_silent_server_costs_one_attempt() {
        let silent = TcpListener::bind("127.0.0.1:0").unwrap();
        let silent_uri = format!("rosrpc://127.0.0.1:{}", silent.local_addr().unwrap().port());
        let s = server();
        let (m, _) = master(vec![silent_uri, s.api().to_string()]);
        let t = ServiceTarget::with(NAME, "/trainer", &m);
        let t0 = Instant::now();
        let res = t.call::<GetModelState>(&req("goal"), &opts(0.4, 10.0), &|| true).unwrap();
        assert_eq!(res.status_message, "state of goal");
        let took = t0.elapsed();
        assert!(took >= Duration::from_millis(400) && took < Duration::from_secs(3), "took {took:?}");
        drop(silent);
    }

    /// Shutdown (`keep_going` false) ends a call at once, while retrying
    /// and while waiting for a header.
    #[test]
    fn a_shutdown_ends_the_call() {
        let t0 = Instant::now();
        let stop_after = move || t0.elapsed() < Duration::from_millis(300);
        let (m, _) = master(vec![format!("rosrpc://127.0.0.1:{}", closed_port())]);
        let t = ServiceTarget::with(NAME, "/trainer", &m);
        let e = t.call::<GetModelState>(&req("robot"), &opts(2.0, 30.0), &stop_after).unwrap_err();
        assert!(matches!(e, CallError::Stopped { .. }), "{e}");
        assert!(t0.elapsed() < Duration::from_secs(2), "took {:?}", t0.elapsed());

        let silent = TcpListener::bind("127.0.0.1:0").unwrap();
        let (m, _) = master(vec![format!("rosrpc://127.0.0.1:{}", silent.local_addr().unwrap().port())]);
        let t = ServiceTarget::with(NAME, "/trainer", &m);
        let t1 = Instant::now();
        let stop_after = move || t1.elapsed() < Duration::from_millis(300);
        let e = t.probe(&opts(10.0, 30.0), &stop_after).unwrap_err();
        assert!(matches!(e, CallError::Stopped { .. }), "{e}");
        assert!(t1.elapsed() < Duration::from_secs(2), "took {:?}", t1.elapsed());
    }

    #[test]
    fn resolving_is_bounded_and_names_the_host() {
        assert_eq!(resolve("127.0.0.1:80", Duration::from_millis(1)).unwrap().len(), 1);
        assert!(resolve("localhost:80", Duration::from_secs(5)).unwrap().iter().all(|a| a.ip().is_loopback()));
        let e = resolve("no-port", Duration::from_secs(5)).unwrap_err();
        assert!(e.contains("no-port"), "{e}");
    }
}
