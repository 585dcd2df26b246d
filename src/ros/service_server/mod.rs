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
//!
//! Here: the server itself (listening, the accept loop, the connection
//! cap, shutdown on drop). Beside it: `connection` (one client's header
//! and requests), `wire` (TCPROS framing); registration with the ROS
//! master over XML-RPC is `crate::master_client` (no rosrust in it).

mod connection;
#[cfg(test)]
mod test_client;
pub(crate) mod wire;

use connection::{serve_connection, Context};
use crate::master_client::Registration;
use rosrust::ServicePair;
use std::collections::HashMap;
use std::io;
use std::net::{Shutdown, SocketAddr, TcpListener, TcpStream, ToSocketAddrs};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::{self, JoinHandle};
use std::time::Duration;
use wire::write_header;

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

#[cfg(test)]
mod tests {
    use super::super::gazebo_msgs::GetModelState;
    use super::test_client::{answer, at_eof, client_header, handler, read_reply_header, request, NAME};
    use super::*;
    use std::io::Write;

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
}
