//! The GUID of an FMU: a hash of its modelDescription.xml, and reading it back out of a committed one.
//!
//! Apart from the description and the writer so that the dependencies run one way:
//! [`crate::description`] (the table; of the crate it imports only the capability flags, [`crate::capabilities`])
//! ← [`crate::xml`] (writes it) ← this
//! module (hashes what the writer writes).

use crate::description::Description;

impl Description {
    /// The GUID: a name-based UUID (v5) of the model description with the GUID left out,
    /// so any change of the interface changes it.
    pub fn guid(&self) -> &str {
        self.guid_cache.guid.get_or_init(|| {
            // uuid::Uuid::new_v5(&NAMESPACE_OID, xml): SHA-1 of the namespace and the text, the text hashed
            // as it is written
            use sha1::Digest;
            struct Hashing(sha1::Sha1);
            impl std::fmt::Write for Hashing {
                fn write_str(&mut self, s: &str) -> std::fmt::Result {
                    self.0.update(s.as_bytes());
                    Ok(())
                }
            }
            let mut h = Hashing(sha1::Sha1::new());
            h.0.update(uuid::Uuid::NAMESPACE_OID.as_bytes());
            crate::xml::write_model_description(&mut h, self, "");
            let digest = h.0.finalize();
            let bytes: [u8; 16] = digest[..16].try_into().expect("SHA-1 has 20 bytes");
            format!("{{{}}}", uuid::Builder::from_sha1_bytes(bytes).into_uuid())
        })
    }

    /// Whether `g` is this FMU's GUID: the one given ahead of time without computing anything, else the
    /// computed [`Description::guid`] (see [`crate::DescriptionCache`]).
    pub fn guid_is(&self, g: &str) -> bool {
        self.guid_cache.ahead == Some(g) || self.guid() == g
    }

    /// The GUID without computing it when it is known ahead of time (for serialized FMU states, which
    /// [`Description::guid_is`] checks).
    pub fn guid_fast(&self) -> &str {
        self.guid_cache.ahead.unwrap_or_else(|| self.guid())
    }
}

/// Length of a GUID as [`crate::Description::guid`] writes it: `{8-4-4-4-12}`.
pub const GUID_LEN: usize = 38;

/// The GUID in a modelDescription.xml (the first `guid="..."` attribute, the root element's), at compile time:
/// what [`crate::committed_guid!`] reads from a committed file. A file without one is a compile error.
pub const fn guid_in(xml: &[u8]) -> [u8; GUID_LEN] {
    const KEY: &[u8] = b"guid=\"";
    let mut i = 0;
    while i + KEY.len() + GUID_LEN < xml.len() {
        let mut k = 0;
        while k < KEY.len() && xml[i + k] == KEY[k] {
            k += 1;
        }
        if k == KEY.len() {
            let start = i + KEY.len();
            assert!(xml[start + GUID_LEN] == b'"' && xml[start] == b'{', "the guid attribute is not a {{8-4-4-4-12}} GUID");
            let mut g = [0u8; GUID_LEN];
            let mut j = 0;
            while j < GUID_LEN {
                g[j] = xml[start + j];
                j += 1;
            }
            return g;
        }
        i += 1;
    }
    panic!("no guid attribute in the modelDescription.xml")
}
