//! FMU states (FMI 2.0 section 2.1.8): in-memory snapshots handed to the importer as opaque
//! tokens, and their serialization to a versioned, portable byte format.
//!
//! Layout (all integers little-endian):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `SBW4WSST` |
//! | 2 | format version (3) |
//! | 2 | length `g` of the GUID |
//! | g | model GUID (UTF-8) |
//! | 8 | layout of the model: a hash of its variable table (names, types, states) |
//! | 8 | length `p` of the payload |
//! | p | payload: instance time, state code, last successful time, sample origin, samples taken, then the model's fields in `Model::visit_state` order (f64 as IEEE bits, i32, bool as one byte, u64, a string as its u32 byte length and UTF-8 bytes), then a hash of the sequence of field types walked |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! A buffer that is truncated, carries another magic, version, GUID or model layout, has a
//! wrong checksum, a payload of the wrong length or field types, a non-finite number, or a
//! string that is not UTF-8 or longer than [`MAX_STRING_BYTES`], is refused before any field
//! is used. Version history: 1 had no layout hashes; 2 added them; 3 added String fields.
//! The test `format_fingerprint_is_versioned` fails when the byte layout changes while
//! [`FORMAT_VERSION`] does not.

use super::checks::MAX_STRING_BYTES;
use super::model::StateVisitor;

const MAGIC: &[u8; 8] = b"SBW4WSST";
pub const FORMAT_VERSION: u16 = 3;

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

/// Tags of the field types, hashed in walk order so that a reader walking another
/// sequence of types than the writer is detected.
const TAG_REAL: u8 = b'R';
const TAG_INTEGER: u8 = b'I';
const TAG_BOOLEAN: u8 = b'B';
const TAG_WORD: u8 = b'W';
const TAG_STRING: u8 = b'S';

/// FNV-1a step over one byte.
fn fnv_step(hash: u64, byte: u8) -> u64 {
    (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// Appends fields to a payload.
struct Writer<'a> {
    out: &'a mut Vec<u8>,
    types: u64,
}

impl StateVisitor for Writer<'_> {
    fn real(&mut self, value: &mut f64) {
        self.types = fnv_step(self.types, TAG_REAL);
        self.out.extend_from_slice(&value.to_bits().to_le_bytes());
    }
    fn integer(&mut self, value: &mut i32) {
        self.types = fnv_step(self.types, TAG_INTEGER);
        self.out.extend_from_slice(&value.to_le_bytes());
    }
    fn boolean(&mut self, value: &mut bool) {
        self.types = fnv_step(self.types, TAG_BOOLEAN);
        self.out.push(u8::from(*value));
    }
    fn word(&mut self, value: &mut u64) {
        self.types = fnv_step(self.types, TAG_WORD);
        self.out.extend_from_slice(&value.to_le_bytes());
    }
    fn string(&mut self, value: &mut String) {
        self.types = fnv_step(self.types, TAG_STRING);
        let len = u32::try_from(value.len()).unwrap_or(u32::MAX);
        self.out.extend_from_slice(&len.to_le_bytes());
        self.out.extend_from_slice(value.as_bytes());
    }
}

/// Reads fields from a payload; running past its end, meeting a malformed field or a
/// non-finite number records why and leaves the value untouched.
struct Reader<'a> {
    bytes: &'a [u8],
    types: u64,
    failure: Option<&'static str>,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self, tag: u8) -> Option<[u8; N]> {
        self.types = fnv_step(self.types, tag);
        if self.failure.is_some() {
            return None;
        }
        if self.bytes.len() < N {
            self.failure = Some("the payload is shorter than this model's layout");
            return None;
        }
        let (head, rest) = self.bytes.split_at(N);
        self.bytes = rest;
        head.try_into().ok()
    }

    fn fail(&mut self, why: &'static str) {
        self.failure.get_or_insert(why);
    }
}

impl StateVisitor for Reader<'_> {
    fn real(&mut self, value: &mut f64) {
        if let Some(b) = self.take::<8>(TAG_REAL) {
            let x = f64::from_bits(u64::from_le_bytes(b));
            if x.is_finite() {
                *value = x;
            } else {
                self.fail("the payload holds a non-finite number");
            }
        }
    }
    fn integer(&mut self, value: &mut i32) {
        if let Some(b) = self.take::<4>(TAG_INTEGER) {
            *value = i32::from_le_bytes(b);
        }
    }
    fn boolean(&mut self, value: &mut bool) {
        match self.take::<1>(TAG_BOOLEAN) {
            Some([0]) => *value = false,
            Some([1]) => *value = true,
            Some(_) => self.fail("a Boolean field is neither 0 nor 1"),
            None => {}
        }
    }
    fn word(&mut self, value: &mut u64) {
        if let Some(b) = self.take::<8>(TAG_WORD) {
            *value = u64::from_le_bytes(b);
        }
    }
    fn string(&mut self, value: &mut String) {
        let Some(len) = self.take::<4>(TAG_STRING) else {
            return;
        };
        let len = u32::from_le_bytes(len) as usize;
        if len > MAX_STRING_BYTES {
            return self.fail("a string is longer than an instance takes");
        }
        if self.bytes.len() < len {
            return self.fail("the payload is shorter than this model's layout");
        }
        let (text, rest) = self.bytes.split_at(len);
        self.bytes = rest;
        match std::str::from_utf8(text) {
            Ok(text) => {
                value.clear();
                value.push_str(text);
            }
            Err(_) => self.fail("a string is not UTF-8"),
        }
    }
}

/// FNV-1a, 64 bit.
fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(FNV_OFFSET, |h, &b| fnv_step(h, b))
}

/// A hash of a model's variable table: names, types and the state list, so a buffer written
/// by another build of the same GUID with variables reordered or retyped is refused.
pub fn layout_of(description: &super::variables::ModelDescription) -> u64 {
    let mut hash = FNV_OFFSET;
    for v in description.variables {
        for b in v.name.bytes().chain([0, v.kind as u8]) {
            hash = fnv_step(hash, b);
        }
    }
    for vr in description.states {
        for b in vr.to_le_bytes() {
            hash = fnv_step(hash, b);
        }
    }
    hash
}

/// Serializes `snapshot` of a model with `guid` and `layout` ([`layout_of`]); `visit` walks
/// the model's fields.
pub fn serialize<M: Clone>(
    guid: &str,
    layout: u64,
    snapshot: &Snapshot<M>,
    visit: impl FnOnce(&mut M, &mut dyn StateVisitor),
) -> Vec<u8> {
    let mut payload = Vec::new();
    let mut writer = Writer {
        out: &mut payload,
        types: FNV_OFFSET,
    };
    let mut clock = snapshot.clock;
    let mut code = u64::from(snapshot.state_code);
    visit_header(&mut writer, &mut clock, &mut code);
    let mut model = snapshot.model.clone();
    visit(&mut model, &mut writer);
    let types = writer.types;
    payload.extend_from_slice(&types.to_le_bytes());

    let mut out = Vec::with_capacity(payload.len() + guid.len() + 36);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&layout.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = checksum(&out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Splits `n` bytes off the front of `rest`, or says what was truncated.
fn split<'a>(rest: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if rest.len() < n {
        return Err(format!("buffer truncated inside the {what}"));
    }
    let (head, tail) = rest.split_at(n);
    *rest = tail;
    Ok(head)
}

fn read_u64(rest: &mut &[u8], what: &str) -> Result<u64, String> {
    let bytes = split(rest, 8, what)?;
    Ok(u64::from_le_bytes(
        bytes.try_into().map_err(|_| what.to_string())?,
    ))
}

/// Reads a buffer written by [`serialize`] for a model with `guid` and `layout` into a
/// snapshot that starts from `template` (a fresh model) and is overwritten field by field.
pub fn deserialize<M>(
    guid: &str,
    layout: u64,
    bytes: &[u8],
    mut template: M,
    visit: impl FnOnce(&mut M, &mut dyn StateVisitor),
) -> Result<Snapshot<M>, String> {
    let header = 8 + 2 + 2;
    if bytes.len() < header + 8 + 8 + 8 {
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
    let mut rest = &body[header..];
    let stored_guid = split(&mut rest, guid_len, "header")?;
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "state belongs to model {} not {guid}",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    if read_u64(&mut rest, "header")? != layout {
        return Err("state was written by a build of this model with other variables".into());
    }
    let len = read_u64(&mut rest, "header")?;
    if len != rest.len() as u64 || rest.len() < 8 {
        return Err(format!(
            "payload length {len} does not match the {} bytes present",
            rest.len()
        ));
    }
    let (payload, types) = rest.split_at(rest.len() - 8);
    let mut reader = Reader {
        bytes: payload,
        types: FNV_OFFSET,
        failure: None,
    };
    let (mut clock, mut code) = (Clock::default(), 0u64);
    visit_header(&mut reader, &mut clock, &mut code);
    visit(&mut template, &mut reader);
    if let Some(why) = reader.failure {
        return Err(why.into());
    }
    if !reader.bytes.is_empty()
        || u64::from_le_bytes(types.try_into().map_err(|_| "types")?) != reader.types
    {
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
        d: String,
    }

    fn visit(t: &mut Toy, v: &mut dyn StateVisitor) {
        v.real(&mut t.a);
        v.integer(&mut t.b);
        v.boolean(&mut t.c);
        v.string(&mut t.d);
    }

    fn sample() -> Snapshot<Toy> {
        Snapshot {
            model: Toy {
                a: 1.5,
                b: -3,
                c: true,
                d: "tyres/ä.tir".into(),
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
        let bytes = serialize("{g}", 7, &sample(), visit);
        let back = deserialize("{g}", 7, &bytes, Toy::default(), visit).unwrap();
        assert_eq!(back.model, sample().model);
        assert_eq!(back.clock, sample().clock);
        assert_eq!(back.state_code, 4);
    }

    #[test]
    fn every_truncation_and_bit_flip_is_refused() {
        let bytes = serialize("{g}", 7, &sample(), visit);
        for n in 0..bytes.len() {
            assert!(deserialize("{g}", 7, &bytes[..n], Toy::default(), visit).is_err());
        }
        for i in 0..bytes.len() * 8 {
            let mut b = bytes.clone();
            b[i / 8] ^= 1 << (i % 8);
            assert!(
                deserialize("{g}", 7, &b, Toy::default(), visit).is_err(),
                "bit {i}"
            );
        }
    }

    #[test]
    fn foreign_guid_is_refused() {
        let bytes = serialize("{a}", 7, &sample(), visit);
        let err = deserialize("{b}", 7, &bytes, Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("belongs to model {a}"), "{err}");
    }

    /// The bytes of a fixed snapshot, fingerprinted. When this test fails, the byte layout
    /// changed: increase `FORMAT_VERSION` (old buffers must be refused by their version, not
    /// misread) and write the new pair here.
    #[test]
    fn format_fingerprint_is_versioned() {
        let bytes = serialize("{g}", 7, &sample(), visit);
        let fingerprint = checksum(&bytes);
        assert_eq!(
            (FORMAT_VERSION, bytes.len(), fingerprint),
            (3, 116, 0x13ab_9f67_46dc_774b),
            "the serialized layout changed: bump FORMAT_VERSION and update this line"
        );
    }

    #[test]
    fn other_layouts_field_types_and_non_finite_numbers_are_refused() {
        let bytes = serialize("{g}", 7, &sample(), visit);
        let err = deserialize("{g}", 8, &bytes, Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("other variables"), "{err}");
        let swapped = |t: &mut Toy, v: &mut dyn StateVisitor| {
            v.real(&mut t.a);
            v.boolean(&mut t.c);
            v.integer(&mut t.b);
            v.string(&mut t.d);
        };
        assert!(deserialize("{g}", 7, &bytes, Toy::default(), swapped).is_err());
        let mut nan = sample();
        nan.model.a = f64::NAN;
        let bytes = serialize("{g}", 7, &nan, visit);
        let err = deserialize("{g}", 7, &bytes, Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("non-finite"), "{err}");
    }

    /// A buffer whose checksum is right but whose string is not UTF-8, or longer than an
    /// instance takes, is refused by the string check itself.
    #[test]
    fn strings_round_trip_and_bad_strings_are_refused() {
        let resealed = |mut bytes: Vec<u8>| {
            let n = bytes.len() - 8;
            let sum = checksum(&bytes[..n]);
            bytes[n..].copy_from_slice(&sum.to_le_bytes());
            bytes
        };
        let mut long = sample();
        long.model.d = "x".repeat(MAX_STRING_BYTES);
        let bytes = serialize("{g}", 7, &long, visit);
        let back = deserialize("{g}", 7, &bytes, Toy::default(), visit).unwrap();
        assert_eq!(back.model.d.len(), MAX_STRING_BYTES);

        long.model.d.push('x');
        let bytes = serialize("{g}", 7, &long, visit);
        let err = deserialize("{g}", 7, &bytes, Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("longer"), "{err}");

        let mut bytes = serialize("{g}", 7, &sample(), visit);
        let at = bytes
            .windows(3)
            .position(|w| {
                w == "ä"
                    .as_bytes()
                    .iter()
                    .chain(b".")
                    .copied()
                    .collect::<Vec<u8>>()
            })
            .unwrap();
        bytes[at] = 0xff;
        let err = deserialize("{g}", 7, &resealed(bytes), Toy::default(), visit)
            .err()
            .unwrap();
        assert!(err.contains("UTF-8"), "{err}");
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
