//! What the tests of the server and of its connections share: a
//! `gazebo_msgs/GetModelState` handler and a raw TCPROS client.

use super::super::gazebo_msgs::{GetModelState, GetModelStateReq, GetModelStateRes};
use super::wire::{encode_header, parse_header};
use rosrust::{Message, RosMsg};
use std::collections::HashMap;
use std::io::{self, Read, Write};
use std::net::TcpStream;

pub(super) const NAME: &str = "/ns/gazebo/get_model_state";

pub(super) fn handler(req: GetModelStateReq) -> Result<GetModelStateRes, String> {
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

pub(super) fn client_header(extra: &[(&str, &str)]) -> Vec<u8> {
    let md5 = GetModelState::md5sum();
    let mut f: Vec<(&str, &str)> = vec![("callerid", "/test"), ("service", NAME), ("md5sum", &md5)];
    f.extend_from_slice(extra);
    // Later fields replace earlier ones when parsed.
    encode_header(&f)
}

pub(super) fn read_reply_header(s: &mut TcpStream) -> HashMap<String, String> {
    let mut len = [0u8; 4];
    s.read_exact(&mut len).unwrap();
    let mut data = vec![0u8; u32::from_le_bytes(len) as usize];
    s.read_exact(&mut data).unwrap();
    parse_header(&data).unwrap()
}

pub(super) fn request(s: &mut TcpStream, model: &str, rel: &str) {
    let req = GetModelStateReq { model_name: model.into(), relative_entity_name: rel.into() };
    s.write_all(&req.encode_vec().unwrap()).unwrap();
}

/// Reads one answer: `Ok(response)` or `Err(error text)`.
pub(super) fn answer(s: &mut TcpStream) -> Result<GetModelStateRes, String> {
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

pub(super) fn at_eof(s: &mut TcpStream) -> bool {
    let mut b = [0u8; 1];
    matches!(s.read(&mut b), Ok(0))
}
