//! The versioned, pointer-free byte blobs that saved states are: 8 magic bytes naming the
//! kind, a little-endian format version, then bincode. One framing for the simulation, the
//! cutting rig and the FMU snapshot.

use crate::error::{Error, Result};
use serde::{Serialize, de::DeserializeOwned};

/// A blob kind: its magic bytes, format version and a name for error messages.
pub struct Kind {
    pub magic: &'static [u8; 8],
    pub version: u32,
    pub what: &'static str,
}

impl Kind {
    pub fn encode<T: Serialize>(&self, value: &T) -> Vec<u8> {
        let mut out = self.magic.to_vec();
        out.extend_from_slice(&self.version.to_le_bytes());
        out.extend(bincode::serialize(value).expect("saved states always serialize"));
        out
    }

    pub fn decode<T: DeserializeOwned>(&self, bytes: &[u8]) -> Result<T> {
        let bad = |detail: String| Error::Parse {
            what: self.what.into(),
            detail,
        };
        if bytes.len() < 12 || &bytes[..8] != self.magic {
            return Err(bad(format!("not a {} (bad magic bytes)", self.what)));
        }
        let version = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if version != self.version {
            return Err(bad(format!(
                "format version {version}, this build reads version {}",
                self.version
            )));
        }
        bincode::deserialize(&bytes[12..]).map_err(|e| bad(e.to_string()))
    }
}
