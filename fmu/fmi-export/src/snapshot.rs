//! FMU states: an owned copy of everything that evolves, and a versioned,
//! pointer-free byte format for it that another instance or process can read.

use crate::instance::State;
use crate::{Experiment, Model};
use bincode::Options;
use serde::{Deserialize, Serialize};

#[derive(Clone, Serialize, Deserialize)]
pub(crate) struct Snapshot<M> {
    pub state: State,
    pub time: f64,
    pub experiment: Experiment,
    pub model: M,
}

const MAGIC: &[u8; 8] = b"FMI2SNAP";
/// Bumped whenever the layout of [`Snapshot`] or of a model's state changes.
const FORMAT_VERSION: u32 = 1;

/// 64-bit FNV-1a: detects corrupted bytes before they are decoded.
pub(crate) fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

/// Layout: magic, format version, GUID length and bytes, payload length, payload
/// (bincode, little-endian, fixed-width integers), checksum of all that precedes it.
pub(crate) fn serialize<M: Model>(snapshot: &Snapshot<M>, guid: &str) -> Vec<u8> {
    let payload = codec().serialize(snapshot).expect("model states serialize");
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 40);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let checksum = fnv1a64(&out);
    out.extend_from_slice(&checksum.to_le_bytes());
    out
}

pub(crate) fn deserialize<M: Model>(bytes: &[u8], guid: &str) -> Result<Snapshot<M>, String> {
    let body_len = bytes.len().checked_sub(8).ok_or("serialized state is too short")?;
    let (body, checksum) = bytes.split_at(body_len);
    if fnv1a64(body).to_le_bytes() != checksum {
        return Err("serialized state is corrupt (checksum mismatch)".into());
    }
    let mut reader = Reader { bytes: body };
    if reader.take(8)? != MAGIC {
        return Err("not a serialized FMU state of this layer (bad magic)".into());
    }
    let version = u32::from_le_bytes(reader.take(4)?.try_into().unwrap());
    if version != FORMAT_VERSION {
        return Err(format!("serialized state has format version {version}, this FMU reads {FORMAT_VERSION}"));
    }
    let guid_len = u32::from_le_bytes(reader.take(4)?.try_into().unwrap()) as usize;
    let stored_guid = reader.take(guid_len)?;
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "serialized state belongs to GUID {}, this FMU is {guid}",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    let payload_len = u64::from_le_bytes(reader.take(8)?.try_into().unwrap());
    let payload = reader.take(usize::try_from(payload_len).map_err(|_| "payload length overflows")?)?;
    if !reader.bytes.is_empty() {
        return Err("serialized state has trailing bytes".into());
    }
    // The limit keeps a crafted length field from allocating more than the input holds.
    let snapshot: Snapshot<M> = codec()
        .with_limit(payload.len() as u64)
        .deserialize(payload)
        .map_err(|e| format!("serialized state does not decode: {e}"))?;
    snapshot.model.check_restored()?;
    Ok(snapshot)
}

fn codec() -> impl Options {
    bincode::DefaultOptions::new().with_fixint_encoding().with_little_endian()
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.bytes.len() {
            return Err("serialized state is truncated".into());
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }
}
