//! FMU states (FMI 2.0 section 2.1.8): in-memory snapshots handed to the importer as opaque
//! tokens, and their serialization to a versioned, portable byte format.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `SBW4WSST` |
//! | 2 | format version (1) |
//! | 2 | length `g` of the GUID |
//! | g | model GUID (UTF-8) |
//! | 8 | length `p` of the payload |
//! | p | payload: instance time, state code, last successful time, sample origin, samples taken, then the model's fields in `Model::visit_state` order (f64 as IEEE bits, i32, bool as one byte, u64) |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! A buffer that is truncated, carries another magic, version or GUID, has a wrong checksum
//! or a payload of the wrong length is refused before any field is used.

use super::model::StateVisitor;

const MAGIC: &[u8; 8] = b"SBW4WSST";
const FORMAT_VERSION: u16 = 1;

/// The instance's time keeping.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Clock {
    /// Current time of the instance.
    pub time: f64,
    /// End of the last completed (sub-)step, for `fmi2LastSuccessfulTime`.
    pub last_successful_time: f64,
    /// Time of sample 0 of a sampled model (the end of initialization).
    pub sample_origin: f64,
    /// Samples taken so far; the next is at `sample_origin + samples_taken * period`.
    pub samples_taken: u64,
}

/// A copy of everything an instance needs to continue from a point in time.
#[derive(Clone)]
pub struct Snapshot<M> {
    pub model: M,
    pub clock: Clock,
    pub state_code: u8,
}

/// The snapshots of one instance, addressed by non-zero tokens that are never reused, so a
/// freed or foreign token is recognised instead of dereferenced.
pub struct SnapshotStore<M> {
    next_token: usize,
    entries: Vec<(usize, Snapshot<M>)>,
}

impl<M> Default for SnapshotStore<M> {
    fn default() -> Self {
        Self {
            next_token: 1,
            entries: Vec::new(),
        }
    }
}

impl<M> SnapshotStore<M> {
    /// Stores a snapshot and returns its token.
    pub fn insert(&mut self, snapshot: Snapshot<M>) -> usize {
        let token = self.next_token;
        self.next_token += 1;
        self.entries.push((token, snapshot));
        token
    }

    /// Replaces the snapshot behind `token`; false if there is none.
    pub fn replace(&mut self, token: usize, snapshot: Snapshot<M>) -> bool {
        match self.get_mut(token) {
            Some(slot) => {
                *slot = snapshot;
                true
            }
            None => false,
        }
    }

    pub fn get(&self, token: usize) -> Option<&Snapshot<M>> {
        self.entries
            .iter()
            .find(|(t, _)| *t == token)
            .map(|(_, s)| s)
    }

    fn get_mut(&mut self, token: usize) -> Option<&mut Snapshot<M>> {
        self.entries
            .iter_mut()
            .find(|(t, _)| *t == token)
            .map(|(_, s)| s)
    }

    /// Frees the snapshot behind `token`; false if there is none.
    pub fn remove(&mut self, token: usize) -> bool {
        let before = self.entries.len();
        self.entries.retain(|(t, _)| *t != token);
        self.entries.len() != before
    }

    /// Number of live snapshots.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

/// Appends fields to a payload.
struct Writer<'a>(&'a mut Vec<u8>);

impl StateVisitor for Writer<'_> {
    fn real(&mut self, value: &mut f64) {
        self.0.extend_from_slice(&value.to_bits().to_le_bytes());
    }
    fn integer(&mut self, value: &mut i32) {
        self.0.extend_from_slice(&value.to_le_bytes());
    }
    fn boolean(&mut self, value: &mut bool) {
        self.0.push(u8::from(*value));
    }
    fn word(&mut self, value: &mut u64) {
        self.0.extend_from_slice(&value.to_le_bytes());
    }
}

/// Reads fields from a payload; running past its end or meeting a malformed field sets
/// `failed` and leaves the value untouched.
struct Reader<'a> {
    bytes: &'a [u8],
    failed: bool,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        if self.failed || self.bytes.len() < N {
            self.failed = true;
            return None;
        }
        let (head, rest) = self.bytes.split_at(N);
        self.bytes = rest;
        head.try_into().ok()
    }
}

impl StateVisitor for Reader<'_> {
    fn real(&mut self, value: &mut f64) {
        if let Some(b) = self.take::<8>() {
            *value = f64::from_bits(u64::from_le_bytes(b));
        }
    }
    fn integer(&mut self, value: &mut i32) {
        if let Some(b) = self.take::<4>() {
            *value = i32::from_le_bytes(b);
        }
    }
    fn boolean(&mut self, value: &mut bool) {
        match self.take::<1>() {
            Some([0]) => *value = false,
            Some([1]) => *value = true,
            _ => self.failed = true,
        }
    }
    fn word(&mut self, value: &mut u64) {
        if let Some(b) = self.take::<8>() {
            *value = u64::from_le_bytes(b);
        }
    }
}

/// FNV-1a, 64 bit.
fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Serializes `snapshot` of a model with `guid`; `visit` walks the model's fields.
pub fn serialize<M: Clone>(
    guid: &str,
    snapshot: &Snapshot<M>,
    visit: impl FnOnce(&mut M, &mut dyn StateVisitor),
) -> Vec<u8> {
    let mut payload = Vec::new();
    let mut writer = Writer(&mut payload);
    let mut clock = snapshot.clock;
    let mut code = u64::from(snapshot.state_code);
    visit_header(&mut writer, &mut clock, &mut code);
    let mut model = snapshot.model.clone();
    visit(&mut model, &mut writer);

    let mut out = Vec::with_capacity(payload.len() + guid.len() + 28);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = checksum(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Reads a buffer written by [`serialize`] for a model with `guid` into a snapshot that
/// starts from `template` (a fresh model) and is overwritten field by field.
pub fn deserialize<M>(
    guid: &str,
    bytes: &[u8],
    mut template: M,
    visit: impl FnOnce(&mut M, &mut dyn StateVisitor),
) -> Result<Snapshot<M>, String> {
    let header = 8 + 2 + 2;
    if bytes.len() < header + 8 + 8 {
        return Err(format!("buffer of {} bytes is too short", bytes.len()));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if &body[..8] != MAGIC {
        return Err("not an sbw4ws FMU state (bad magic)".into());
    }
    let version = u16::from_le_bytes([body[8], body[9]]);
    if version != FORMAT_VERSION {
        return Err(format!("format version {version} is not {FORMAT_VERSION}"));
    }
    let sum = u64::from_le_bytes(sum.try_into().map_err(|_| "bad checksum field")?);
    if checksum(body) != sum {
        return Err("checksum mismatch: the buffer is corrupted".into());
    }
    let guid_len = usize::from(u16::from_le_bytes([body[10], body[11]]));
    let rest = &body[header..];
    if rest.len() < guid_len + 8 {
        return Err("buffer truncated inside the header".into());
    }
    let (stored_guid, rest) = rest.split_at(guid_len);
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "state belongs to model {} not {guid}",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    let (len, payload) = rest.split_at(8);
    let len = u64::from_le_bytes(len.try_into().map_err(|_| "bad length field")?);
    if len != payload.len() as u64 {
        return Err(format!(
            "payload length {len} does not match the {} bytes present",
            payload.len()
        ));
    }
    let mut reader = Reader {
        bytes: payload,
        failed: false,
    };
    let (mut clock, mut code) = (Clock::default(), 0u64);
    visit_header(&mut reader, &mut clock, &mut code);
    visit(&mut template, &mut reader);
    if reader.failed || !reader.bytes.is_empty() {
        return Err("payload does not match this model's layout".into());
    }
    Ok(Snapshot {
        model: template,
        clock,
        state_code: u8::try_from(code).map_err(|_| "bad state code")?,
    })
}

/// The instance-level fields that precede the model's.
fn visit_header(v: &mut dyn StateVisitor, clock: &mut Clock, code: &mut u64) {
    v.real(&mut clock.time);
    v.word(code);
    v.real(&mut clock.last_successful_time);
    v.real(&mut clock.sample_origin);
    v.word(&mut clock.samples_taken);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Default, PartialEq, Debug)]
    struct Toy {
        a: f64,
        b: i32,
        c: bool,
    }

    fn visit(t: &mut Toy, v: &mut dyn StateVisitor) {
        v.real(&mut t.a);
        v.integer(&mut t.b);
        v.boolean(&mut t.c);
    }

    fn sample() -> Snapshot<Toy> {
        Snapshot {
            model: Toy {
                a: 1.5,
                b: -3,
                c: true,
            },
            clock: Clock {
                time: 0.25,
                last_successful_time: 0.25,
                sample_origin: 0.0,
                samples_taken: 3,
            },
            state_code: 4,
        }
    }

    #[test]
    fn round_trip() {
        let bytes = serialize("{g}", &sample(), visit);
        let back = deserialize("{g}", &bytes, Toy::default(), visit).unwrap();
        assert_eq!(back.model, sample().model);
        assert_eq!(back.clock, sample().clock);
        assert_eq!(back.state_code, 4);
    }

    #[test]
    fn every_truncation_and_bit_flip_is_refused() {
        let bytes = serialize("{g}", &sample(), visit);
        for n in 0..bytes.len() {
            assert!(deserialize("{g}", &bytes[..n], Toy::default(), visit).is_err());
        }
        for i in 0..bytes.len() * 8 {
            let mut b = bytes.clone();
            b[i / 8] ^= 1 << (i % 8);
            assert!(
                deserialize("{g}", &b, Toy::default(), visit).is_err(),
                "bit {i}"
            );
        }
    }

    #[test]
    fn foreign_guid_is_refused() {
        let bytes = serialize("{a}", &sample(), visit);
        let err = deserialize("{b}", &bytes, Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("belongs to model {a}"), "{err}");
    }

    #[test]
    fn tokens_are_not_reused() {
        let mut store = SnapshotStore::default();
        let t1 = store.insert(sample());
        assert!(store.remove(t1));
        let t2 = store.insert(sample());
        assert_ne!(t1, t2);
        assert!(store.get(t1).is_none());
        assert!(!store.remove(t1));
    }
}
