//! The live view's front door: lashsim's own listener in front of the Foxglove SDK's server,
//! so that what clients can cost the serving process is bounded (issue 31, N9).
//!
//! # Why a door
//!
//! The SDK's `WebSocketServer` (0.30) takes every connection it is offered, and bounds what it
//! queues for a client in messages, not bytes (`message_backlog_size`); on top of that queue,
//! tungstenite's write buffer has no limit (`max_write_buffer_size` is `usize::MAX`). Nothing in
//! its API refuses a client, or disconnects one. So a client that connects, subscribes and never
//! reads held about 3 MiB of the launcher's memory for good, and any number of them could connect
//! (31 of them beside one reading client: 92.6 MiB, in the test of `tests/e2e/foxglove.rs`).
//!
//! So lashsim binds the user's address itself and runs the SDK's server on `127.0.0.1:0` behind
//! it. Each accepted connection is one task that connects to the SDK and passes the bytes both
//! ways, and holds the limits the SDK has not:
//!
//! - **At most [`MAX_CLIENTS`] connections.** One more is answered `503 Service Unavailable`
//!   with a one-line reason, and closed; the server prints one line naming the refused peer
//!   (at most [`REFUSAL_LINES_BURST`] lines at once, then one a second: a flood is counted, not
//!   echoed). A connection that has not completed its WebSocket handshake within
//!   [`HANDSHAKE_TIMEOUT`] is closed, so that silent connections do not hold the places.
//! - **At most [`CLIENT_BACKLOG_BYTES`] waiting for each client.** The door reads what the SDK
//!   sends a client as it comes, whether the client reads or not, so that the SDK's own queue
//!   stays near empty. It splits the bytes into WebSocket frames: the SDK's frames are unmasked,
//!   and tungstenite sends each message as one final frame and compresses nothing (it has no
//!   permessage-deflate), so a frame is a message. When a client's backlog would pass the
//!   limit, the oldest frames that may be dropped are dropped, as the SDK drops its oldest: the
//!   binary frames whose first payload byte is the protocol's opcode 0x01, Message Data. The
//!   rest (the server's info, the channels' advertisements, statuses, the close) are never
//!   dropped; if those alone would pass the limit, the client is disconnected and the server
//!   says so. The client's socket's send buffer is set to [`CLIENT_SEND_BUFFER`] too, so that
//!   the kernel holds little more (it would grow it to 4 MB for a client that does not read).
//! - **Client to server, at most [`MAX_CLIENT_MESSAGE_BYTES`] a message.** The bytes are copied
//!   through a buffer of their own, read only when the last read has been passed on; the door
//!   follows the client's frame headers (without unmasking) and disconnects a client whose
//!   message, its fragments summed, passes the limit, which the SDK would otherwise buffer whole
//!   (tungstenite admits 64 MiB). The request before the handshake may be [`MAX_HTTP_HEAD`].
//!
//! The door runs on the server's runtime (one thread, nice 10): it adds one copy of each byte
//! and a loopback hop, a few hundred kilobytes a second per client at the server's forwarding
//! caps, and never waits for a client: a slow one loses samples, never the run.
//!
//! The framing and the budgets are sans-IO ([`Outbox`], [`Inbox`]), tested on their own below;
//! [`connection`] drives them.

use std::net::SocketAddr;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::time::Duration;

use tokio::io::{AsyncReadExt as _, AsyncWriteExt as _};
use tokio::net::{TcpListener, TcpStream};

/// Connections served at once (the next is refused): a live view is for the people watching a
/// run (a handful), and each client costs the serving process up to
/// [`CLIENT_BACKLOG_BYTES`] and its buffers: sixteen cost it about 26 MiB
/// (`tests/e2e/foxglove.rs` measures it, and allows 40). The run's own cost does not grow with
/// them: the server encodes each message once.
pub const MAX_CLIENTS: usize = 16;
/// Bytes waiting for one client, at most, before its oldest samples are dropped: about three
/// seconds of what the server sends a client at its forwarding caps (300 KB/s, measured with a
/// client reading every channel of a run at full speed), which rides out a hiccup of the network or of the client;
/// a client further behind than that is behind for good, and its oldest samples are worth least.
/// Seventy times the largest message that may not be dropped (the channels' advertisement with
/// their schemas, 15 KB).
pub const CLIENT_BACKLOG_BYTES: usize = 1 << 20;
/// The largest message a client may send, its fragments summed. A client sends subscriptions
/// (a few dozen bytes a channel); this server offers it nothing larger to send (no publishing,
/// services, parameters or assets).
pub const MAX_CLIENT_MESSAGE_BYTES: usize = 64 << 10;
/// The longest HTTP request or response head passed through before the handshake.
pub const MAX_HTTP_HEAD: usize = 16 << 10;
/// How long a connection may take to complete its WebSocket handshake.
pub const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(10);
/// The send buffer of a client's socket (Linux doubles it for its bookkeeping): about a second
/// of the stream at the server's caps, more than any link's bandwidth-delay product at that rate.
pub const CLIENT_SEND_BUFFER: usize = 256 << 10;
/// The door's lines (refusals, disconnections) printed at once; then one a second, the others
/// only counted.
pub const REFUSAL_LINES_BURST: u32 = 32;
/// How long a connection whose server side has closed may take to pass on what is left.
const CLOSE_GRACE: Duration = Duration::from_secs(1);
/// Refused connections answered at once; past them a connection is closed unanswered.
const MAX_REFUSING: usize = 32;
/// What the door reads from the SDK at a time, and what it writes to a client at a time.
const CHUNK: usize = 64 << 10;
/// What it reads from a client at a time.
const CLIENT_CHUNK: usize = 16 << 10;

/// What the door did, for the server's closing line.
#[derive(Debug, Default)]
pub struct Stats {
    /// Connections refused past [`MAX_CLIENTS`].
    pub refused: AtomicU64,
    /// Message Data frames dropped for clients that fell behind.
    pub dropped: AtomicU64,
    /// Clients disconnected by a limit.
    pub cut: AtomicU64,
    /// Connections open now.
    pub open: AtomicUsize,
    /// The door's lines on standard error.
    lines: Lines,
}

/// A token bucket of lines: [`REFUSAL_LINES_BURST`] at once, one more a second; the lines past
/// it are left out (what they would say is counted in [`Stats`]).
#[derive(Debug)]
struct Lines(std::sync::Mutex<(f64, std::time::Instant)>);

impl Default for Lines {
    fn default() -> Self {
        Lines(std::sync::Mutex::new((f64::from(REFUSAL_LINES_BURST), std::time::Instant::now())))
    }
}

impl Lines {
    fn say(&self, line: std::fmt::Arguments) {
        let mut b = self.0.lock().unwrap_or_else(|e| e.into_inner());
        let now = std::time::Instant::now();
        b.0 = (b.0 + now.duration_since(b.1).as_secs_f64()).min(f64::from(REFUSAL_LINES_BURST));
        b.1 = now;
        if b.0 >= 1.0 {
            b.0 -= 1.0;
            lashsim_bus::writeln_err(&line.to_string());
        }
    }
}

/// Why a connection was closed by the door.
#[derive(Debug, PartialEq, Eq)]
pub enum Cut {
    /// What may not be dropped would pass the client's backlog.
    Backlog(usize),
    /// The SDK's response before the handshake was not HTTP, or too long.
    BadResponse,
    /// The client's request head passed [`MAX_HTTP_HEAD`].
    RequestTooLong,
    /// The client's message passed [`MAX_CLIENT_MESSAGE_BYTES`]; its length so far.
    MessageTooLong(u64),
    /// A control frame longer than the protocol allows (125 bytes).
    BadControlFrame,
}

impl std::fmt::Display for Cut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Cut::Backlog(n) => write!(
                f,
                "it does not read: {n} bytes of messages that cannot be dropped would wait for it, past the limit of {} bytes",
                CLIENT_BACKLOG_BYTES
            ),
            Cut::BadResponse => write!(f, "the Foxglove server's handshake response was not HTTP"),
            Cut::RequestTooLong => write!(f, "its HTTP request passed {MAX_HTTP_HEAD} bytes"),
            Cut::MessageTooLong(n) => {
                write!(f, "it sent a message of {n} bytes or more, past the limit of {MAX_CLIENT_MESSAGE_BYTES}")
            }
            Cut::BadControlFrame => write!(f, "it sent a control frame longer than 125 bytes"),
        }
    }
}

/// A WebSocket frame header's fields, from its first bytes; `None` until they are all there.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Header {
    fin: bool,
    rsv: u8,
    opcode: u8,
    masked: bool,
    /// The header's length: 2 to 14 bytes.
    len: usize,
    payload: u64,
}

impl Header {
    fn parse(b: &[u8]) -> Option<Header> {
        if b.len() < 2 {
            return None;
        }
        let masked = b[1] & 0x80 != 0;
        let (ext, payload) = match b[1] & 0x7f {
            126 => (2, u64::from(u16::from_be_bytes(b.get(2..4)?.try_into().ok()?))),
            127 => (8, u64::from_be_bytes(b.get(2..10)?.try_into().ok()?)),
            n => (0, u64::from(n)),
        };
        let len = 2 + ext + if masked { 4 } else { 0 };
        (b.len() >= len).then_some(Header {
            fin: b[0] & 0x80 != 0,
            rsv: (b[0] >> 4) & 0x7,
            opcode: b[0] & 0x0f,
            masked,
            len,
            payload,
        })
    }
}

/// The longest frame header plus the first payload byte.
const HEAD_MAX: usize = 15;

/// A frame waiting for a client.
#[derive(Debug)]
struct Frame {
    bytes: Vec<u8>,
    droppable: bool,
}

#[derive(Debug)]
enum OutState {
    /// The SDK's handshake response, until its blank line.
    Http(Vec<u8>),
    /// Not upgraded (the SDK refused the handshake): bytes pass as they come, until it closes.
    Raw,
    /// A frame's header and its first payload byte, being gathered.
    Head([u8; HEAD_MAX], usize),
    /// A frame's payload: gathered into the frame, or skipped (the frame dropped); bytes left.
    Payload(Option<Frame>, u64),
}

/// What the SDK sends one client, split into frames, queued within a budget in bytes: the
/// oldest Message Data frames are dropped to keep under it.
#[derive(Debug)]
pub struct Outbox {
    limit: usize,
    state: OutState,
    queue: std::collections::VecDeque<Frame>,
    /// Bytes of the frames in `queue`.
    queued: usize,
    /// Bytes taken from the queue for the socket (no longer droppable), and how many are written.
    stage: Vec<u8>,
    staged_pos: usize,
    upgraded: bool,
    /// Frames dropped since the last [`Outbox::take_dropped`].
    dropped: u64,
}

impl Outbox {
    /// An outbox holding at most `limit` bytes (the frame being gathered included).
    pub fn new(limit: usize) -> Self {
        Outbox {
            limit,
            state: OutState::Http(Vec::new()),
            queue: Default::default(),
            queued: 0,
            stage: Vec::new(),
            staged_pos: 0,
            upgraded: false,
            dropped: 0,
        }
    }

    /// Bytes waiting for the client: queued, staged, and the frame being gathered.
    pub fn backlog(&self) -> usize {
        let gathering = match &self.state {
            OutState::Payload(Some(f), _) => f.bytes.capacity(),
            _ => 0,
        };
        self.queued + (self.stage.len() - self.staged_pos) + gathering
    }

    /// Whether the SDK has answered the handshake with 101 Switching Protocols.
    pub fn upgraded(&self) -> bool {
        self.upgraded
    }

    /// Frames dropped since the last call.
    pub fn take_dropped(&mut self) -> u64 {
        std::mem::take(&mut self.dropped)
    }

    /// Whether nothing waits for the client.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty() && self.staged_pos == self.stage.len()
    }

    fn push(&mut self, frame: Frame) {
        self.queued += frame.bytes.len();
        self.queue.push_back(frame);
    }

    /// Drop the oldest droppable frames until `more` bytes fit; whether they do.
    fn make_room(&mut self, more: u64) -> bool {
        while self.backlog() as u64 + more > self.limit as u64 {
            let Some(i) = self.queue.iter().position(|f| f.droppable) else { return false };
            let f = self.queue.remove(i).expect("a position found in the queue");
            self.queued -= f.bytes.len();
            self.dropped += 1;
        }
        true
    }

    /// Pass on undroppable bytes (the handshake, a refusal the SDK made), within the budget.
    fn push_raw(&mut self, bytes: &[u8]) -> Result<(), Cut> {
        if bytes.is_empty() {
            return Ok(());
        }
        if !self.make_room(bytes.len() as u64) {
            return Err(Cut::Backlog(self.backlog() + bytes.len()));
        }
        self.push(Frame { bytes: bytes.to_vec(), droppable: false });
        Ok(())
    }

    /// Take bytes the SDK sent.
    pub fn feed(&mut self, mut bytes: &[u8]) -> Result<(), Cut> {
        while !bytes.is_empty() {
            match &mut self.state {
                OutState::Http(head) => {
                    let from = head.len().saturating_sub(3);
                    head.extend_from_slice(bytes);
                    let Some(end) = head[from..].windows(4).position(|w| w == b"\r\n\r\n").map(|i| from + i + 4) else {
                        if head.len() > MAX_HTTP_HEAD {
                            return Err(Cut::BadResponse);
                        }
                        return Ok(());
                    };
                    let head = std::mem::take(head);
                    let (response, rest) = head.split_at(end);
                    let status = response.split(|&b| b == b' ').nth(1);
                    if !response.starts_with(b"HTTP/1.") {
                        return Err(Cut::BadResponse);
                    }
                    self.upgraded = status == Some(b"101".as_slice());
                    self.state = if self.upgraded { OutState::Head([0; HEAD_MAX], 0) } else { OutState::Raw };
                    self.push_raw(response)?;
                    let rest = rest.to_vec();
                    return self.feed(&rest);
                }
                OutState::Raw => {
                    let b = bytes;
                    bytes = &[];
                    self.push_raw(b)?;
                }
                OutState::Head(buf, n) => {
                    // Gather the header, then the first payload byte (the protocol's opcode),
                    // a byte at a time at most 15 times a frame.
                    let take = (HEAD_MAX - *n).min(bytes.len());
                    buf[*n..*n + take].copy_from_slice(&bytes[..take]);
                    let have = *n + take;
                    let Some(h) = Header::parse(&buf[..have]) else {
                        *n = have;
                        bytes = &bytes[take..];
                        continue;
                    };
                    let first = if h.payload > 0 {
                        if have < h.len + 1 {
                            *n = have;
                            bytes = &bytes[take..];
                            continue;
                        }
                        Some(buf[h.len])
                    } else {
                        None
                    };
                    // What of this read went into the head: the header and the first byte.
                    let used = h.len + usize::from(first.is_some());
                    let consumed = used - *n;
                    let head: Vec<u8> = buf[..used].to_vec();
                    bytes = &bytes[consumed..];
                    let droppable = h.fin && h.rsv == 0 && h.opcode == 2 && !h.masked && first == Some(0x01);
                    let total = h.len as u64 + h.payload;
                    let left = h.payload - u64::from(first.is_some());
                    let frame = if self.make_room(total) {
                        let mut f = Vec::with_capacity(total as usize);
                        f.extend_from_slice(&head);
                        Some(Frame { bytes: f, droppable })
                    } else if droppable {
                        self.dropped += 1;
                        None
                    } else {
                        return Err(Cut::Backlog(self.backlog().saturating_add(total.min(usize::MAX as u64) as usize)));
                    };
                    self.state = OutState::Payload(frame, left);
                    self.finish_frame();
                }
                OutState::Payload(frame, left) => {
                    let take = (*left).min(bytes.len() as u64) as usize;
                    if let Some(f) = frame {
                        f.bytes.extend_from_slice(&bytes[..take]);
                    }
                    *left -= take as u64;
                    bytes = &bytes[take..];
                    self.finish_frame();
                }
            }
        }
        Ok(())
    }

    /// Queue the frame gathered, once its last byte is in.
    fn finish_frame(&mut self) {
        if let OutState::Payload(_, 0) = self.state
            && let OutState::Payload(f, _) = std::mem::replace(&mut self.state, OutState::Head([0; HEAD_MAX], 0))
            && let Some(f) = f
        {
            self.push(f);
        }
    }

    /// The bytes to write to the client next (empty: none wait).
    pub fn staged(&mut self) -> &[u8] {
        if self.staged_pos == self.stage.len() {
            self.stage.clear();
            self.staged_pos = 0;
            if self.stage.capacity() > 2 * CHUNK {
                self.stage = Vec::new();
            }
            if let Some(front) = self.queue.front()
                && front.bytes.len() >= CHUNK
            {
                // A large frame goes as it is, not copied.
                let f = self.queue.pop_front().expect("a front");
                self.queued -= f.bytes.len();
                self.stage = f.bytes;
            } else {
                while let Some(front) = self.queue.front()
                    && (self.stage.is_empty() || self.stage.len() + front.bytes.len() <= CHUNK)
                {
                    let f = self.queue.pop_front().expect("a front");
                    self.queued -= f.bytes.len();
                    self.stage.extend_from_slice(&f.bytes);
                }
            }
        }
        &self.stage[self.staged_pos..]
    }

    /// `n` of the staged bytes have been written.
    pub fn consumed(&mut self, n: usize) {
        self.staged_pos = (self.staged_pos + n).min(self.stage.len());
    }
}

#[derive(Debug)]
enum InState {
    /// The request head: how many bytes of it, and of `\r\n\r\n` matched.
    Http(usize, usize),
    Head([u8; 14], usize),
    Payload(u64),
}

/// What a client sends, followed frame by frame (the bytes pass unchanged), to hold the limits.
#[derive(Debug)]
pub struct Inbox {
    state: InState,
    /// The data message being received: its bytes so far, fragments summed.
    message: u64,
}

impl Default for Inbox {
    fn default() -> Self {
        Inbox { state: InState::Http(0, 0), message: 0 }
    }
}

impl Inbox {
    /// Look at bytes the client sent.
    pub fn scan(&mut self, mut bytes: &[u8]) -> Result<(), Cut> {
        while !bytes.is_empty() {
            match &mut self.state {
                InState::Http(seen, matched) => {
                    let mut i = 0;
                    while i < bytes.len() && *matched < 4 {
                        let want = b"\r\n\r\n"[*matched];
                        *matched = if bytes[i] == want {
                            *matched + 1
                        } else if bytes[i] == b'\r' {
                            1
                        } else {
                            0
                        };
                        i += 1;
                    }
                    *seen += i;
                    if *seen > MAX_HTTP_HEAD {
                        return Err(Cut::RequestTooLong);
                    }
                    if *matched == 4 {
                        self.state = InState::Head([0; 14], 0);
                    }
                    bytes = &bytes[i..];
                }
                InState::Head(buf, n) => {
                    let take = (14 - *n).min(bytes.len());
                    buf[*n..*n + take].copy_from_slice(&bytes[..take]);
                    let have = *n + take;
                    let Some(h) = Header::parse(&buf[..have]) else {
                        *n = have;
                        bytes = &bytes[take..];
                        continue;
                    };
                    bytes = &bytes[h.len - *n..];
                    if h.opcode >= 8 {
                        if h.payload > 125 || !h.fin {
                            return Err(Cut::BadControlFrame);
                        }
                    } else {
                        self.message = if h.opcode == 0 { self.message.saturating_add(h.payload) } else { h.payload };
                        if self.message > MAX_CLIENT_MESSAGE_BYTES as u64 {
                            return Err(Cut::MessageTooLong(self.message));
                        }
                        if h.fin {
                            self.message = 0;
                        }
                    }
                    self.state = if h.payload == 0 { InState::Head([0; 14], 0) } else { InState::Payload(h.payload) };
                }
                InState::Payload(left) => {
                    let take = (*left).min(bytes.len() as u64);
                    *left -= take;
                    bytes = &bytes[take as usize..];
                    if *left == 0 {
                        self.state = InState::Head([0; 14], 0);
                    }
                }
            }
        }
        Ok(())
    }
}

/// The answer to a connection past [`MAX_CLIENTS`].
fn refusal() -> Vec<u8> {
    let body = format!(
        "lashsim: this live view serves {MAX_CLIENTS} connections already, its limit; try again once one has closed\n"
    );
    format!(
        "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: {}\r\nRetry-After: 5\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .into_bytes()
}

/// Set a client socket's send buffer ([`CLIENT_SEND_BUFFER`]); a failure leaves the kernel's.
fn limit_send_buffer(s: &TcpStream) {
    use std::os::fd::AsRawFd as _;
    let size = CLIENT_SEND_BUFFER as libc::c_int;
    #[allow(unsafe_code)]
    // SAFETY: the descriptor is the stream's own, open for the call; the option's value is a
    // c_int that lives across it, and its size is given.
    unsafe {
        let _ = libc::setsockopt(
            s.as_raw_fd(),
            libc::SOL_SOCKET,
            libc::SO_SNDBUF,
            (&size as *const libc::c_int).cast(),
            std::mem::size_of::<libc::c_int>() as libc::socklen_t,
        );
    }
}

/// Accept connections on `listener` for the SDK's server at `sdk` until the task is aborted.
pub async fn accept(listener: TcpListener, sdk: SocketAddr, stats: Arc<Stats>) {
    let refusing = Arc::new(AtomicUsize::new(0));
    let mut failing = false;
    loop {
        let (stream, peer) = match listener.accept().await {
            Ok(x) => {
                failing = false;
                x
            }
            Err(e) => {
                // Out of descriptors, or a connection reset before it was taken: go on after a
                // pause (the SDK's own loop would stop listening for good); said once a spell.
                if !failing {
                    lashsim_bus::writeln_err(&format!("warning: foxglove: accepting a connection: {e}"));
                }
                failing = true;
                tokio::time::sleep(Duration::from_millis(100)).await;
                continue;
            }
        };
        if stats.open.load(Ordering::Relaxed) >= MAX_CLIENTS {
            stats.refused.fetch_add(1, Ordering::Relaxed);
            let answered = refusing.load(Ordering::Relaxed) < MAX_REFUSING;
            stats.lines.say(format_args!(
                "foxglove: refused {peer}: {MAX_CLIENTS} connections are open, the limit ({})",
                if answered { "answered 503" } else { "closed unanswered: too many refused at once" }
            ));
            if answered {
                refusing.fetch_add(1, Ordering::Relaxed);
                let refusing = refusing.clone();
                tokio::spawn(async move {
                    refuse(stream).await;
                    refusing.fetch_sub(1, Ordering::Relaxed);
                });
            }
            continue;
        }
        stats.open.fetch_add(1, Ordering::Relaxed);
        let stats = stats.clone();
        tokio::spawn(async move {
            struct Open(Arc<Stats>);
            impl Drop for Open {
                fn drop(&mut self) {
                    self.0.open.fetch_sub(1, Ordering::Relaxed);
                }
            }
            let open = Open(stats);
            if let Err(cut) = connection(stream, sdk, &open.0).await {
                open.0.cut.fetch_add(1, Ordering::Relaxed);
                open.0.lines.say(format_args!("foxglove: disconnected {peer}: {cut}"));
            }
        });
    }
}

/// Answer a connection past the limit: read its request (so that closing does not reset the
/// connection before the answer is read), answer 503, and close.
async fn refuse(mut s: TcpStream) {
    let _ = tokio::time::timeout(Duration::from_secs(2), async {
        let mut inbox = Inbox::default();
        let mut buf = [0u8; 4096];
        while matches!(inbox.state, InState::Http(..)) {
            match s.read(&mut buf).await {
                Ok(0) | Err(_) => return,
                Ok(n) if inbox.scan(&buf[..n]).is_err() => break,
                Ok(_) => {}
            }
        }
        if s.write_all(&refusal()).await.is_ok() && s.shutdown().await.is_ok() {
            // Until the client closes: what it sends is read and dropped.
            while matches!(s.read(&mut buf).await, Ok(n) if n > 0) {}
        }
    })
    .await;
}

/// Serve one client: connect to the SDK and pass the bytes both ways within the limits, until
/// either side closes. A limit passed is the error; a connection that merely ends is not.
async fn connection(mut client: TcpStream, sdk: SocketAddr, stats: &Stats) -> Result<(), Cut> {
    let Ok(mut upstream) = TcpStream::connect(sdk).await else { return Ok(()) };
    limit_send_buffer(&client);
    let _ = client.set_nodelay(true);
    let _ = upstream.set_nodelay(true);
    let (mut cr, mut cw) = client.split();
    let (mut sr, mut sw) = upstream.split();
    let mut outbox = Outbox::new(CLIENT_BACKLOG_BYTES);
    let mut inbox = Inbox::default();
    let mut sbuf = vec![0u8; CHUNK];
    // Read into `cbuf`; what was read waits in `pending` until the SDK has taken it.
    let mut cbuf = vec![0u8; CLIENT_CHUNK];
    let mut pending = vec![0u8; CLIENT_CHUNK];
    let (mut c_pos, mut c_len) = (0usize, 0usize);
    let handshake_by = tokio::time::Instant::now() + HANDSHAKE_TIMEOUT;
    let (mut sdk_open, mut client_open) = (true, true);
    let mut close_by: Option<tokio::time::Instant> = None;
    let r = loop {
        let upgraded = outbox.upgraded();
        let staged = outbox.staged();
        let writing = !staged.is_empty();
        let deadline = close_by.unwrap_or(handshake_by);
        let timed = close_by.is_some() || !upgraded;
        tokio::select! {
            r = sr.read(&mut sbuf), if sdk_open => match r {
                Ok(0) | Err(_) => {
                    sdk_open = false;
                    close_by = Some(tokio::time::Instant::now() + CLOSE_GRACE);
                }
                Ok(n) => {
                    let fed = outbox.feed(&sbuf[..n]);
                    stats.dropped.fetch_add(outbox.take_dropped(), Ordering::Relaxed);
                    if let Err(cut) = fed {
                        break Err(cut);
                    }
                }
            },
            r = cw.write(staged), if writing => match r {
                Ok(n) if n > 0 => outbox.consumed(n),
                _ => break Ok(()),
            },
            r = cr.read(&mut cbuf), if client_open && c_pos == c_len => match r {
                Ok(0) | Err(_) => {
                    client_open = false;
                    let _ = sw.shutdown().await;
                }
                Ok(n) => {
                    if let Err(cut) = inbox.scan(&cbuf[..n]) {
                        break Err(cut);
                    }
                    std::mem::swap(&mut cbuf, &mut pending);
                    (c_pos, c_len) = (0, n);
                }
            },
            r = sw.write(&pending[c_pos..c_len]), if c_pos < c_len => match r {
                Ok(n) if n > 0 => c_pos += n,
                _ => break Ok(()),
            },
            () = tokio::time::sleep_until(deadline), if timed => break Ok(()),
        }
        if !sdk_open && outbox.is_empty() {
            break Ok(());
        }
    };
    stats.dropped.fetch_add(outbox.take_dropped(), Ordering::Relaxed);
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A server frame: unmasked, final.
    fn frame(opcode: u8, payload: &[u8]) -> Vec<u8> {
        let mut f = vec![0x80 | opcode];
        match payload.len() {
            n if n < 126 => f.push(n as u8),
            n if n < 65536 => {
                f.push(126);
                f.extend_from_slice(&(n as u16).to_be_bytes());
            }
            n => {
                f.push(127);
                f.extend_from_slice(&(n as u64).to_be_bytes());
            }
        }
        f.extend_from_slice(payload);
        f
    }

    /// A Message Data frame of `n` payload bytes, its sequence number in the bytes after the opcode.
    fn data(seq: u32, n: usize) -> Vec<u8> {
        let mut p = vec![0x01];
        p.extend_from_slice(&seq.to_le_bytes());
        p.resize(n, 0xab);
        frame(2, &p)
    }

    const OK: &[u8] = b"HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\n\r\n";

    /// Everything the outbox would write, drained.
    fn drain(o: &mut Outbox) -> Vec<u8> {
        let mut out = Vec::new();
        loop {
            let s = o.staged().to_vec();
            if s.is_empty() {
                return out;
            }
            o.consumed(s.len());
            out.extend_from_slice(&s);
        }
    }

    /// The frames in `bytes` after the handshake response: (opcode, payload).
    fn frames(mut bytes: &[u8]) -> Vec<(u8, Vec<u8>)> {
        let mut v = Vec::new();
        while !bytes.is_empty() {
            let h = Header::parse(bytes).unwrap();
            let end = h.len + h.payload as usize;
            v.push((h.opcode, bytes[h.len..end].to_vec()));
            bytes = &bytes[end..];
        }
        v
    }

    #[test]
    fn bytes_pass_unchanged_in_any_split() {
        let mut input = OK.to_vec();
        input.extend(frame(1, br#"{"op":"serverInfo"}"#));
        input.extend(data(0, 300));
        input.extend(data(1, 70_000));
        input.extend(frame(1, &[b'x'; 200]));
        input.extend(frame(8, &[]));
        for chunk in [1, 2, 3, 7, 14, 15, 16, 1000, 1 << 20] {
            let mut o = Outbox::new(CLIENT_BACKLOG_BYTES);
            for c in input.chunks(chunk) {
                o.feed(c).unwrap();
            }
            assert!(o.upgraded());
            assert_eq!(drain(&mut o), input, "chunks of {chunk}");
            assert_eq!(o.take_dropped(), 0);
            assert!(o.is_empty() && o.backlog() == 0);
        }
    }

    #[test]
    fn the_oldest_message_data_goes_first_and_the_rest_stays() {
        let mut o = Outbox::new(10_000);
        o.feed(OK).unwrap();
        o.feed(&frame(1, br#"{"op":"advertise"}"#)).unwrap();
        for seq in 0..100 {
            o.feed(&data(seq, 1000)).unwrap();
            // A binary frame of another opcode (Time, 0x02) is never dropped.
            if seq == 50 {
                o.feed(&frame(2, &[0x02, 1, 2, 3])).unwrap();
            }
            assert!(o.backlog() <= 10_000, "{}", o.backlog());
        }
        let out = drain(&mut o);
        let got = frames(&out[OK.len()..]);
        assert_eq!(got[0], (1, br#"{"op":"advertise"}"#.to_vec()));
        assert!(got.contains(&(2, vec![0x02, 1, 2, 3])));
        let seqs: Vec<u32> = got
            .iter()
            .filter(|(op, p)| *op == 2 && p[0] == 1)
            .map(|(_, p)| u32::from_le_bytes(p[1..5].try_into().unwrap()))
            .collect();
        // The newest kept, in order, as many as fit.
        assert_eq!(*seqs.last().unwrap(), 99);
        assert!(seqs.windows(2).all(|w| w[1] == w[0] + 1), "{seqs:?}");
        assert!(seqs.len() >= 8, "{seqs:?}");
        assert_eq!(o.take_dropped(), 100 - seqs.len() as u64);
    }

    #[test]
    fn what_cannot_be_dropped_past_the_limit_cuts_the_client() {
        let mut o = Outbox::new(10_000);
        o.feed(OK).unwrap();
        o.feed(&data(0, 5000)).unwrap();
        for _ in 0..9 {
            o.feed(&frame(1, &[b'a'; 1000])).unwrap();
        }
        // The data frame went to make room; text frames alone now pass the limit.
        assert_eq!(o.take_dropped(), 1);
        assert!(matches!(o.feed(&frame(1, &[b'a'; 1000])), Err(Cut::Backlog(_))));
    }

    #[test]
    fn a_message_data_frame_larger_than_the_limit_is_skipped_without_being_held() {
        let mut o = Outbox::new(10_000);
        o.feed(OK).unwrap();
        let big = data(7, 50_000);
        for c in big.chunks(4096) {
            o.feed(c).unwrap();
            assert!(o.backlog() <= 10_000);
        }
        o.feed(&data(8, 100)).unwrap();
        assert_eq!(o.take_dropped(), 1);
        let out = drain(&mut o);
        assert_eq!(&out[OK.len()..], &data(8, 100)[..]);
        // A text frame larger than the limit cannot be dropped: the client is cut at its header.
        let mut header = vec![0x81, 127];
        header.extend_from_slice(&(1u64 << 40).to_be_bytes());
        header.push(b'{');
        assert!(matches!(o.feed(&header), Err(Cut::Backlog(_))));
    }

    #[test]
    fn fragments_compressed_and_masked_frames_are_never_dropped() {
        let mut o = Outbox::new(3000);
        o.feed(OK).unwrap();
        // Not final: the first fragment of a message.
        let mut f = data(0, 1000);
        f[0] &= 0x7f;
        o.feed(&f).unwrap();
        // RSV1 (compressed).
        let mut c = data(1, 1000);
        c[0] |= 0x40;
        o.feed(&c).unwrap();
        assert!(matches!(o.feed(&data(2, 1500)), Ok(())));
        assert_eq!(o.take_dropped(), 1, "the new droppable frame is the one that goes");
        assert!(o.feed(&frame(1, &[b'x'; 1500])).is_err());
    }

    #[test]
    fn a_refused_handshake_passes_through_and_garbage_is_an_error() {
        let mut o = Outbox::new(CLIENT_BACKLOG_BYTES);
        let resp = b"HTTP/1.1 400 Bad Request\r\ncontent-length: 5\r\n\r\nnope!";
        o.feed(resp).unwrap();
        assert!(!o.upgraded());
        assert_eq!(drain(&mut o), resp);
        let mut o = Outbox::new(CLIENT_BACKLOG_BYTES);
        assert_eq!(o.feed(b"SSH-2.0-x\r\n\r\n"), Err(Cut::BadResponse));
        let mut o = Outbox::new(CLIENT_BACKLOG_BYTES);
        assert_eq!(o.feed(&vec![b'a'; MAX_HTTP_HEAD + 1]), Err(Cut::BadResponse));
    }

    /// A client frame: masked.
    fn masked(fin: bool, opcode: u8, n: usize) -> Vec<u8> {
        let mut f = vec![if fin { 0x80 } else { 0 } | opcode];
        match n {
            n if n < 126 => f.push(0x80 | n as u8),
            n if n < 65536 => {
                f.push(0x80 | 126);
                f.extend_from_slice(&(n as u16).to_be_bytes());
            }
            n => {
                f.push(0x80 | 127);
                f.extend_from_slice(&(n as u64).to_be_bytes());
            }
        }
        f.extend_from_slice(&[1, 2, 3, 4]);
        f.resize(f.len() + n, 0x55);
        f
    }

    const GET: &[u8] = b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n\r\n";

    #[test]
    fn client_messages_are_held_to_their_limit_fragments_summed() {
        let mut ok = GET.to_vec();
        ok.extend(masked(true, 1, 100));
        ok.extend(masked(true, 9, 4));
        ok.extend(masked(true, 2, MAX_CLIENT_MESSAGE_BYTES));
        ok.extend(masked(false, 1, 30_000));
        ok.extend(masked(true, 10, 0));
        ok.extend(masked(true, 0, 30_000));
        for chunk in [1, 5, 13, 4096] {
            let mut i = Inbox::default();
            for c in ok.chunks(chunk) {
                i.scan(c).unwrap();
            }
        }
        let mut i = Inbox::default();
        i.scan(GET).unwrap();
        i.scan(&masked(false, 1, 40_000)).unwrap();
        assert!(matches!(i.scan(&masked(true, 0, 40_000)), Err(Cut::MessageTooLong(80_000))));
        let mut i = Inbox::default();
        i.scan(GET).unwrap();
        // Refused at the header: the payload need not come.
        assert!(matches!(i.scan(&masked(true, 2, 1 << 30)[..14]), Err(Cut::MessageTooLong(_))));
        let mut i = Inbox::default();
        i.scan(GET).unwrap();
        assert_eq!(i.scan(&masked(true, 9, 126)), Err(Cut::BadControlFrame));
        let mut i = Inbox::default();
        assert_eq!(i.scan(&vec![b'a'; MAX_HTTP_HEAD + 1]), Err(Cut::RequestTooLong));
    }
}
