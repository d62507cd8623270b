//! Does iceoryx2 0.10's zenoh link carry a reliable (no overflow, blocking) service with no loss?
use std::time::{Duration, Instant};
use iceoryx2::prelude::*;
use iceoryx2_integrations_zenoh_link_carrier::ZenohCarrier;
use iceoryx2_link::Link;
use iceoryx2_link_tunnel::Tunnel;

#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[repr(C)]
struct Msg { step: u64, pad: [f64; 20] }

fn config(domain: &str) -> iceoryx2::config::Config {
    let mut c = iceoryx2::config::Config::default();
    c.global.set_root_path(&iceoryx2::prelude::Path::new(format!("/tmp/uplink-{domain}/").as_bytes()).unwrap());
    c
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let (mode, domain) = (a[1].as_str(), a[2].as_str());
    let cfg = config(domain);
    let node = NodeBuilder::new().config(&cfg).create::<ipc::Service>().unwrap();
    let name: ServiceName = "exp/motion".try_into().unwrap();
    let reliable = |n: &Node<ipc::Service>| n.service_builder(&name).publish_subscribe::<Msg>()
        .enable_safe_overflow(false).subscriber_max_buffer_size(2048).history_size(0)
        .max_publishers(a.get(4).map_or(1, |s| s.parse().unwrap())).max_subscribers(2).open_or_create();
    match mode {
        "pub" => {
            let n: u64 = a[3].parse().unwrap();
            let s = reliable(&node).unwrap();
            let p = s.publisher_builder().backpressure_strategy(BackpressureStrategy::RetryUntilDelivered).create().unwrap();
            let t = Instant::now();
            while s.dynamic_config().number_of_subscribers() < 1 { std::thread::sleep(Duration::from_millis(10)); if t.elapsed().as_secs() > 20 { panic!("no subscriber") } }
            std::thread::sleep(Duration::from_millis(3000));
            let t = Instant::now();
            for i in 0..n { p.send_copy(Msg { step: i, pad: [0.0; 20] }).unwrap(); }
            println!("pub: sent {n} in {:?}", t.elapsed());
            std::thread::sleep(Duration::from_secs(3));
        }
        "sub" => {
            let t0 = Instant::now(); let s = loop { match node.service_builder(&name).publish_subscribe::<Msg>().open() { Ok(s) => break s, Err(e) => { if t0.elapsed().as_secs() > 20 { println!("sub: open failed: {e:?}"); return } std::thread::sleep(Duration::from_millis(5)) } } }; println!("sub: mirror opened: buffer {} overflow {}", s.static_config().subscriber_max_buffer_size(), s.static_config().has_safe_overflow());
            let sub = s.subscriber_builder().create().unwrap();
            let (mut got, mut gaps, mut last) = (0u64, 0u64, None::<u64>);
            let mut idle = Instant::now();
            while idle.elapsed() < Duration::from_secs(if got == 0 { 30 } else { 4 }) {
                match sub.receive().unwrap() {
                    Some(m) => { if let Some(l) = last { if m.step != l + 1 { gaps += m.step - l - 1 } } last = Some(m.step); got += 1; idle = Instant::now(); }
                    None => std::thread::sleep(Duration::from_micros(100)),
                }
            }
            println!("sub: received {got}, missing inside the stream {gaps}, last {last:?}");
        }
        "link" => {
            let ep = &a[3];
            let json = if ep.starts_with("listen:") { format!(r#"{{mode:"peer",listen:{{endpoints:["{}"]}},scouting:{{multicast:{{enabled:false}},gossip:{{enabled:false}}}}}}"#, &ep[7..]) }
                       else { format!(r#"{{mode:"peer",listen:{{endpoints:[]}},connect:{{endpoints:["{}"]}},scouting:{{multicast:{{enabled:false}},gossip:{{enabled:false}}}}}}"#, &ep[8..]) };
            let zc = zenoh::Config::from_json5(&json).unwrap();
            let carrier = ZenohCarrier::create(zc).unwrap();
            let mut link = Link::new(node, Tunnel::new(carrier, &cfg));
            let t = Instant::now();
            while t.elapsed() < Duration::from_secs(25) {
                let _ = link.discover();
                let _ = link.propagate();
                std::thread::sleep(Duration::from_micros(200));
            }
        }
        _ => unreachable!(),
    }
}
