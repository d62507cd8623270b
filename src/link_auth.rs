//! The link's authentication: a secret both sides read from a file only their user can read.
//!
//! Two layers, each enough against a peer without the secret:
//! - **zenoh's user/password authentication** (`transport/auth/usrpwd`): a peer that cannot
//!   answer the listener's challenge with the password derived from the secret is refused
//!   before any message of it is read. zenoh checks the opener only (the listener does not
//!   prove itself to the opener), so
//! - **every message the link acts on carries an HMAC-SHA256 tag** under a key derived from the
//!   secret, over its run, its channel, its kind, a nonce of the side that checks it and its
//!   sequence number: ship motion and the trailer's outputs, credit, `done`, the ready and
//!   export announcements, the live copies and the run's description and scenario. A message
//!   whose tag does not verify is dropped and counted, never acted on; a tag of an earlier
//!   link (another nonce) or of another channel or run does not verify.
//!
//! Without a secret the tags are computed under a public key: they keep apart two links that
//! share endpoints by mistake, and authenticate nothing. Such a link talks to the loopback
//! interface only (`ZenohArgs::config` refuses any other address).

use std::io::Read as _;
use std::path::Path;

use anyhow::{Context as _, Result, bail};
use hmac::{Hmac, Mac as _};
use sha2::Sha256;

type HmacSha256 = Hmac<Sha256>;

/// The length of a tag, bytes.
pub const TAG: usize = 32;
/// The shortest secret accepted, bytes (after surrounding white space is trimmed): 128 bits of
/// hexadecimal text.
pub const MIN_SECRET: usize = 32;
/// The longest secret file read, bytes.
pub const MAX_SECRET_FILE: u64 = 4096;

/// The key every tag of a link is made under.
#[derive(Clone)]
pub struct Auth {
    key: [u8; 32],
    /// Whether the key comes from a secret (else it is public and authenticates nothing).
    pub authenticated: bool,
}

impl std::fmt::Debug for Auth {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Auth").field("authenticated", &self.authenticated).finish_non_exhaustive()
    }
}

fn hmac(key: &[u8], parts: &[&[u8]]) -> HmacSha256 {
    let mut m = HmacSha256::new_from_slice(key).expect("HMAC takes a key of any length");
    for p in parts {
        // Each part with its length: ("ab", "c") and ("a", "bc") are different messages.
        m.update(&(p.len() as u64).to_le_bytes());
        m.update(p);
    }
    m
}

impl Auth {
    /// A link without a secret: tags under a public key.
    pub fn public() -> Self {
        let key = hmac(b"lashsim link", &[b"no secret: this key is public and authenticates nothing"]).finalize();
        Self { key: key.into_bytes().into(), authenticated: false }
    }

    /// The secret in `path`: a regular file of this user's, readable by nobody else, of at
    /// least [`MIN_SECRET`] bytes of text.
    pub fn from_file(path: &Path) -> Result<Self> {
        use std::os::unix::fs::MetadataExt as _;
        let f = path.display();
        let m = std::fs::metadata(path).with_context(|| format!("--secret {f}: cannot read the secret"))?;
        if !m.is_file() {
            bail!("--secret {f}: is not a regular file; a secret is a file (`lashsim link-secret FILE` makes one)");
        }
        // The process's own user: the owner of /proc/self.
        let uid = std::fs::metadata("/proc/self").map(|p| p.uid()).unwrap_or(m.uid());
        if m.uid() != uid {
            bail!("--secret {f}: belongs to user {}, not to this user ({uid}): a secret is its user's own", m.uid());
        }
        if m.mode() & 0o077 != 0 {
            bail!(
                "--secret {f}: its mode is {:o}, readable or writable by others: `chmod 600 {f}` (a secret is for \
                 its user alone)",
                m.mode() & 0o777
            );
        }
        if m.len() > MAX_SECRET_FILE {
            bail!("--secret {f}: {} bytes: a secret file is at most {MAX_SECRET_FILE} bytes", m.len());
        }
        let mut text = Vec::new();
        std::fs::File::open(path)
            .and_then(|file| file.take(MAX_SECRET_FILE + 1).read_to_end(&mut text))
            .with_context(|| format!("--secret {f}: cannot read the secret"))?;
        if text.len() as u64 > MAX_SECRET_FILE {
            bail!("--secret {f}: grew past {MAX_SECRET_FILE} bytes while read");
        }
        let secret = text.trim_ascii();
        if secret.len() < MIN_SECRET {
            bail!(
                "--secret {f}: {} bytes: a secret is at least {MIN_SECRET} bytes (`lashsim link-secret FILE` makes \
                 one of 256 random bits)",
                secret.len()
            );
        }
        let key = hmac(secret, &[b"lashsim link v1: message key"]).finalize();
        Ok(Self { key: key.into_bytes().into(), authenticated: true })
    }

    /// The password zenoh's user/password authentication asks of a peer: derived from the
    /// secret, so that the secret itself is never written anywhere.
    pub fn zenoh_password(&self) -> String {
        hex(&hmac(&self.key, &[b"zenoh usrpwd password"]).finalize().into_bytes())
    }

    /// The tag of a message made of `parts`.
    pub fn tag(&self, parts: &[&[u8]]) -> [u8; TAG] {
        hmac(&self.key, parts).finalize().into_bytes().into()
    }

    /// Whether `tag` is the tag of `parts` (in constant time).
    pub fn verify(&self, parts: &[&[u8]], tag: &[u8]) -> bool {
        same_tag(&self.tag(parts), tag)
    }
}

/// Whether `got` is the tag `expected`, compared in constant time: the side that checks a
/// message makes the tag it should carry with the same function the side that sends it used.
pub fn same_tag(expected: &[u8; TAG], got: &[u8]) -> bool {
    got.len() == TAG && expected.iter().zip(got).fold(0u8, |acc, (a, b)| acc | (a ^ b)) == 0
}

/// `N` random bytes from the kernel, `what` they are for in the error.
fn random<const N: usize>(what: &str) -> Result<[u8; N]> {
    let mut n = [0u8; N];
    std::fs::File::open("/dev/urandom")
        .and_then(|mut f| f.read_exact(&mut n))
        .with_context(|| format!("reading /dev/urandom for {what}"))?;
    Ok(n)
}

/// A fresh random nonce: one per link, per side and channel, so that no tag of an earlier
/// link verifies in this one.
pub fn nonce() -> Result<[u8; 16]> {
    random("the link's nonce")
}

/// Lower-case hexadecimal.
pub fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// The bytes of lower-case hexadecimal `s`, if it is that.
pub fn unhex(s: &str) -> Option<Vec<u8>> {
    if !s.len().is_multiple_of(2) {
        return None;
    }
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(s.get(i..i + 2)?, 16).ok()).collect()
}

/// `lashsim link-secret FILE`: a new secret of 256 random bits, in a new file of mode 600.
pub fn make_secret(path: &Path) -> Result<()> {
    use std::io::Write as _;
    use std::os::unix::fs::OpenOptionsExt as _;
    let bytes: [u8; 32] = random("the secret")?;
    let mut f = std::fs::OpenOptions::new().write(true).create_new(true).mode(0o600).open(path).with_context(|| {
        format!("{}: cannot create the secret (an existing file is never replaced)", path.display())
    })?;
    f.write_all(format!("{}\n", hex(&bytes)).as_bytes())
        .and_then(|()| f.sync_all())
        .with_context(|| format!("{}: cannot write the secret", path.display()))?;
    Ok(())
}

/// Whether the host of `tcp/HOST:PORT` is a loopback address (or `localhost`).
pub fn is_loopback(endpoint: &str) -> bool {
    let Some(addr) = endpoint.split_once('/').map(|(_, a)| a.split(['?', '#']).next().unwrap_or("")) else {
        return false;
    };
    let Some((host, _port)) = addr.rsplit_once(':') else { return false };
    let host = host.trim_start_matches('[').trim_end_matches(']');
    host == "localhost" || host.parse::<std::net::IpAddr>().is_ok_and(|ip| ip.is_loopback())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RFC 4231, test case 2: HMAC-SHA256 of "what do ya want for nothing?" under "Jefe". The
    /// framing of [`Auth::tag`] (lengths before parts) is checked by its own property below,
    /// the primitive here against the published vector.
    #[test]
    fn the_mac_is_hmac_sha256_as_rfc_4231_gives_it() {
        let mut m = HmacSha256::new_from_slice(b"Jefe").unwrap();
        m.update(b"what do ya want for nothing?");
        assert_eq!(hex(&m.finalize().into_bytes()), "5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
    }

    #[test]
    fn a_tag_verifies_only_its_own_parts_under_its_own_key() {
        let a = Auth::public();
        let t = a.tag(&[b"ab", b"c"]);
        assert!(a.verify(&[b"ab", b"c"], &t));
        assert!(!a.verify(&[b"a", b"bc"], &t), "the parts' boundaries are in the tag");
        assert!(!a.verify(&[b"ab", b"d"], &t));
        assert!(!a.verify(&[b"ab", b"c"], &t[..31]));
        let dir = std::env::temp_dir().join(format!("lashsim-auth-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("secret");
        let _ = std::fs::remove_file(&f);
        make_secret(&f).unwrap();
        let s = Auth::from_file(&f).unwrap();
        assert!(s.authenticated && !s.verify(&[b"ab", b"c"], &t), "another key, another tag");
        assert!(make_secret(&f).is_err(), "an existing secret is never replaced");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn loopback_hosts_are_told_from_others() {
        for e in ["tcp/127.0.0.1:7447", "tcp/127.3.2.1:1", "tcp/[::1]:7447", "tcp/localhost:7447"] {
            assert!(is_loopback(e), "{e}");
        }
        for e in ["tcp/0.0.0.0:7447", "tcp/[::]:0", "tcp/192.168.1.10:7447", "tcp/example.org:7447", "tcp/127.0.0.1"] {
            assert!(!is_loopback(e), "{e}");
        }
    }
}
