//! A client of the ROS master's XML-RPC API, without rosrust: what our
//! service server (`ros::service_server`: `registerService`,
//! `unregisterService`) and our service client (`ros::service_client`:
//! `lookupService`) need: XML-RPC calls over HTTP/1.0, with timeouts (name resolution included) and
//! a cap on the answer read.

use std::io::{self, Read, Write};
use std::net::TcpStream;
use std::time::Duration;

/// Connect, read and write timeout of each master call.
const MASTER_TIMEOUT: Duration = Duration::from_secs(10);
/// Largest master answer read.
const MAX_MASTER_ANSWER: u64 = 1024 * 1024;

/// What `registerService` was called with, to undo it.
pub(crate) struct Registration {
    pub(crate) master_uri: String,
    pub(crate) caller_id: String,
    pub(crate) caller_api: String,
    pub(crate) service: String,
    pub(crate) service_api: String,
}

impl Registration {
    pub(crate) fn register(&self) -> Result<(), String> {
        let args = [&self.caller_id, &self.service, &self.service_api, &self.caller_api];
        master_call(&self.master_uri, "registerService", &args, MASTER_TIMEOUT)
            .map(drop)
            .map_err(|e| format!("registerService {} at {}: {e}", self.service, self.master_uri))
    }

    pub(crate) fn unregister(&self) -> Result<(), String> {
        let args = [&self.caller_id, &self.service, &self.service_api];
        master_call(&self.master_uri, "unregisterService", &args, Duration::from_secs(2))
            .map(drop)
            .map_err(|e| format!("unregisterService {} at {}: {e}", self.service, self.master_uri))
    }
}

/// `lookupService`: the `rosrpc://host:port` URI of `service`'s provider,
/// asked by `caller_id`; each step within `timeout`. An unknown service is
/// an `Err` naming it (the master's "no provider").
pub(crate) fn lookup_service(master_uri: &str, caller_id: &str, service: &str, timeout: Duration) -> Result<String, String> {
    let args = [&caller_id.to_string(), &service.to_string()];
    let (_, uri) = master_call(master_uri, "lookupService", &args, timeout)?;
    if uri.is_empty() {
        return Err(format!("the master has no URI for {service}"));
    }
    Ok(uri)
}

/// One XML-RPC call with string arguments to the master (HTTP/1.0 POST);
/// returns the status message and the value (as text) of a
/// `[1, message, value]` answer.
fn master_call(uri: &str, method: &str, args: &[&String], timeout: Duration) -> Result<(String, String), String> {
    let rest = uri.strip_prefix("http://").ok_or_else(|| format!("not an http:// URI: {uri}"))?;
    let (authority, path) = match rest.find('/') {
        Some(i) => (&rest[..i], &rest[i..]),
        None => (rest, "/"),
    };
    let addr = *crate::ros::service_client::resolve(authority, timeout)?
        .first()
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

fn parse_master_answer(http: &str) -> Result<(String, String), String> {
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
        Ok((message, scalar(2).unwrap_or_default()))
    } else {
        Err(format!("the master answered {code}: {message}"))
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::TcpListener;
    use std::thread;

    #[test]
    fn master_answers_are_parsed() {
        let ok = "HTTP/1.0 200 OK\r\nContent-Type: text/xml\r\n\r\n<?xml version='1.0'?>\n<methodResponse>\n<params>\n<param>\n<value><array><data>\n<value><int>1</int></value>\n<value><string>Registered [/sim] as provider of [/gazebo/x]</string></value>\n<value><int>1</int></value>\n</data></array></value>\n</param>\n</params>\n</methodResponse>\n";
        let (message, value) = parse_master_answer(ok).unwrap();
        assert_eq!(message, "Registered [/sim] as provider of [/gazebo/x]");
        assert_eq!(value, "1");
        let lookup = "HTTP/1.0 200 OK\r\n\r\n<methodResponse><params><param><value><array><data><value><int>1</int></value><value><string>rosrpc URI: [rosrpc://localhost:4321]</string></value><value><string>rosrpc://localhost:4321</string></value></data></array></value></param></params></methodResponse>";
        assert_eq!(parse_master_answer(lookup).unwrap().1, "rosrpc://localhost:4321");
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
