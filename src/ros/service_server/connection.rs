//! One client connection of a service: its header checked (or refused
//! with an error header), then requests answered until it ends, within the
//! server's [`Limits`].

use super::wire::{read_body, read_exact_by, read_header, write_answer, write_header};
use super::Limits;
use rosrust::{RosMsg, ServicePair};
use std::collections::HashMap;
use std::io;
use std::net::{Shutdown, TcpStream};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::Instant;

/// What every connection of one service shares.
pub(super) struct Context<T, F> {
    pub(super) service: String,
    pub(super) caller_id: String,
    pub(super) md5sum: String,
    pub(super) msg_type: String,
    pub(super) limits: Limits,
    pub(super) handler: F,
    pub(super) _pair: std::marker::PhantomData<fn() -> T>,
}

/// How a connection ended, for the tests.
#[derive(Debug, PartialEq, Eq)]
pub(super) enum Ended {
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
pub(super) fn serve_connection<T, F>(mut stream: TcpStream, ctx: &Context<T, F>) -> io::Result<Ended>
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

#[cfg(test)]
mod tests {
    use crate::ros::gazebo_msgs::{GetModelState, GetModelStateReq, GetModelStateRes};
    use super::super::test_client::{answer, at_eof, client_header, handler, read_reply_header, request, NAME};
    use super::super::wire::encode_header;
    use super::*;
    use rosrust::Message;
    use std::io::Write;
    use std::net::TcpListener;
    use std::thread::{self, JoinHandle};
    use std::time::Duration;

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
}
