//! TCPROS framing: connection headers (length-prefixed `key=value`
//! fields), request bodies read by a deadline without trusting a claimed
//! length, and answers (ok byte, length, response or error text).

use rosrust::RosMsg;
use std::collections::HashMap;
use std::io::{self, Read, Write};
use std::net::TcpStream;
use std::time::Instant;

/// Fills `buf` by `deadline` (`None`: no limit). End of stream is
/// `UnexpectedEof`, the deadline `TimedOut`.
pub(crate) fn read_exact_by(stream: &mut TcpStream, buf: &mut [u8], deadline: Option<Instant>) -> io::Result<()> {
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
pub(crate) fn read_body(stream: &mut TcpStream, len: usize, deadline: Option<Instant>) -> io::Result<Vec<u8>> {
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
pub(crate) fn read_header(stream: &mut TcpStream, max: u32, deadline: Instant) -> io::Result<HashMap<String, String>> {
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
pub(crate) fn parse_header(mut data: &[u8]) -> io::Result<HashMap<String, String>> {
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

pub(crate) fn encode_header(fields: &[(&str, &str)]) -> Vec<u8> {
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

pub(crate) fn write_header(stream: &mut TcpStream, fields: &[(&str, &str)]) -> io::Result<()> {
    stream.write_all(&encode_header(fields))
}

/// Ok byte, length, response or error text, in one write.
pub(crate) fn write_answer<R: RosMsg>(stream: &mut TcpStream, answer: Result<R, String>) -> io::Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
