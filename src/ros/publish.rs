//! Publishing messages exactly as built.
//!
//! Trap: rosrust's `Publisher::send` rewrites `header.stamp` with its own
//! clock when the stamp is zero, and `header.seq` when the sequence number is
//! zero. The simulator's stamps are often exactly zero (at start-up and after
//! every `reset_simulation`), and rosrust's clock is either wall time or the
//! `/clock` value it last received, so such a message would carry a wrong
//! stamp. [`Exact`] wraps a message in a type with the same name, md5sum and
//! wire format whose header hook is the trait's no-op; [`Outlet`] numbers the
//! messages itself.

use super::error::RosError;
use rosrust::{Message, RosMsg};
use std::io;

/// A message sent as is: same type name, md5sum, definition and bytes as `T`,
/// but rosrust leaves its header alone.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Exact<T>(pub T);

impl<T: Message> Message for Exact<T> {
    fn msg_definition() -> String {
        T::msg_definition()
    }
    fn md5sum() -> String {
        T::md5sum()
    }
    fn msg_type() -> String {
        T::msg_type()
    }
    // `set_header` keeps the trait's default: do nothing.
}

impl<T: RosMsg> RosMsg for Exact<T> {
    fn encode<W: io::Write>(&self, w: W) -> io::Result<()> {
        self.0.encode(w)
    }
    fn decode<R: io::Read>(r: R) -> io::Result<Self> {
        T::decode(r).map(Exact)
    }
}

/// A publisher that numbers its messages (`header.seq`, from 0) and skips the
/// work of building a message nobody listens to (unless latched).
pub struct Outlet<T: Message> {
    publisher: rosrust::Publisher<Exact<T>>,
    topic: String,
    seq: u32,
    latched: bool,
    /// [`wanted_by_others`](Self::wanted_by_others)'s last answer and the
    /// subscriber count it was given for: the names are looked at (a
    /// `Vec<String>` copy) only when the count changes, not once per step.
    others: Option<(usize, bool)>,
}

impl<T: Message> Outlet<T> {
    /// Advertises `topic` (resolved by rosrust against the node namespace).
    pub fn new(topic: &str, queue_size: usize, latched: bool) -> Result<Self, RosError> {
        let mut publisher = rosrust::publish::<Exact<T>>(topic, queue_size)
            .map_err(|e| RosError::ros("advertise", topic, e))?;
        publisher.set_latching(latched);
        Ok(Self {
            publisher,
            topic: topic.to_string(),
            seq: 0,
            latched,
            others: None,
        })
    }

    /// True when a message would reach someone: a subscriber is connected, or
    /// the topic is latched (a late subscriber gets the last message).
    pub fn wanted(&self) -> bool {
        self.latched || self.publisher.subscriber_count() > 0
    }

    /// Like [`wanted`](Self::wanted), but a subscriber named `me` (this
    /// node's own name) does not count. rosrust subscribes every node with
    /// `/use_sim_time` to `/clock`, the simulator included, and the
    /// simulator does not need its own clock back.
    pub fn wanted_by_others(&mut self, me: &str) -> bool {
        if self.latched {
            return true;
        }
        let count = self.publisher.subscriber_count();
        match self.others {
            Some((c, wanted)) if c == count => wanted,
            _ => {
                // A subscriber that left and another that came between two
                // calls leave the count alone; names are re-read whenever
                // the count differs, and a stale answer lasts until then.
                let wanted = count > 0 && self.publisher.subscriber_names().iter().any(|n| n != me);
                self.others = Some((count, wanted));
                wanted
            }
        }
    }

    /// Builds (with the next sequence number) and sends a message if
    /// [`wanted`](Self::wanted); returns whether it was sent.
    pub fn publish_with(&mut self, build: impl FnOnce(u32) -> T) -> Result<bool, RosError> {
        if !self.wanted() {
            return Ok(false);
        }
        self.send(build)
    }

    /// Builds and sends unconditionally (the caller decided it is wanted).
    pub fn send(&mut self, build: impl FnOnce(u32) -> T) -> Result<bool, RosError> {
        let msg = build(self.seq);
        self.seq = self.seq.wrapping_add(1);
        self.publisher
            .send(Exact(msg))
            .map_err(|e| RosError::ros("publish on", &self.topic, e))?;
        Ok(true)
    }

    /// Number of connected subscribers.
    pub fn subscriber_count(&self) -> usize {
        self.publisher.subscriber_count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rosrust_msg::sensor_msgs::LaserScan;

    #[test]
    fn exact_keeps_type_md5_and_bytes() {
        assert_eq!(Exact::<LaserScan>::md5sum(), LaserScan::md5sum());
        assert_eq!(Exact::<LaserScan>::msg_type(), "sensor_msgs/LaserScan");
        let mut scan = LaserScan::default();
        scan.header.frame_id = "base_scan".into();
        scan.ranges = vec![1.0, f32::INFINITY, 0.5];
        let ours = Exact(scan.clone()).encode_vec().unwrap();
        assert_eq!(ours, scan.encode_vec().unwrap());
        let back = Exact::<LaserScan>::decode_slice(&ours).unwrap();
        assert_eq!(back.0, scan);
    }

    #[test]
    fn exact_leaves_a_zero_stamp_alone() {
        use std::sync::atomic::AtomicUsize;
        use std::sync::Arc;
        struct Fixed;
        impl rosrust::Clock for Fixed {
            fn now(&self) -> rosrust::Time {
                rosrust::Time { sec: 123, nsec: 0 }
            }
            fn sleep(&self, _: rosrust::Duration) {}
            fn wait_until(&self, _: rosrust::Time) {}
        }
        let clock: Arc<dyn rosrust::Clock> = Arc::new(Fixed);
        let seq = Arc::new(AtomicUsize::new(7));
        let mut plain = LaserScan::default();
        plain.set_header(&clock, &seq);
        assert_eq!(plain.header.stamp.sec, 123, "rosrust rewrites a zero stamp");
        let mut ours = Exact(LaserScan::default());
        ours.set_header(&clock, &seq);
        assert_eq!(ours.0.header.stamp.sec, 0);
        assert_eq!(ours.0.header.seq, 0);
    }
}
