//! Content hashes of what the tool writes and reads back: a record (a study point, a shard's
//! points, a line of a sweep's checkpoint) carries the SHA-256 of its own JSON, and a record
//! whose content does not match it is refused as edited or damaged.

use serde::Serialize;
use sha2::{Digest, Sha256};

/// SHA-256 (hex) of the canonical JSON of `v`: compact, the keys of every object sorted. Every
/// `f64` reads back to the same bits (serde_json's `float_roundtrip`), so a record read back
/// gives the same text and the same hash, whatever the order of the fields in the file.
pub fn content_sha<T: Serialize + ?Sized>(v: &T) -> String {
    // plain data (no map with non-string keys) always converts; serde_json's maps are sorted
    let text = serde_json::to_value(v)
        .and_then(|v| serde_json::to_string(&v))
        .unwrap_or_default();
    sha256_hex(text.as_bytes())
}

/// SHA-256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}

/// Whether `s` is a SHA-256 in hex as the tool writes it (64 lowercase hex digits).
pub fn is_sha(s: &str) -> bool {
    s.len() == 64 && s.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sha_is_64_lowercase_hex_digits() {
        assert!(is_sha(&content_sha("x")));
        assert!(!is_sha("abc"));
        assert!(!is_sha(&"é".repeat(32)));
        assert!(!is_sha(&"A".repeat(64)));
    }

    #[test]
    fn the_canonical_json_sorts_the_keys() {
        // serde_json's maps are sorted (no `preserve_order`): the hash does not depend on the
        // order of the fields in a file
        let a: serde_json::Value =
            serde_json::from_str(r#"{"b":1,"a":[2.5,{"d":1,"c":2}]}"#).unwrap();
        assert_eq!(
            serde_json::to_string(&a).unwrap(),
            r#"{"a":[2.5,{"c":2,"d":1}],"b":1}"#
        );
        let b: serde_json::Value =
            serde_json::from_str(r#"{"a":[2.5,{"c":2,"d":1}],"b":1}"#).unwrap();
        assert_eq!(content_sha(&a), content_sha(&b));
    }

    #[test]
    fn the_content_hash_survives_a_round_trip_through_the_text() {
        let v: Vec<f64> = (1..2000)
            .map(|i| 1.0 / i as f64 * 1e-7_f64.powi(i % 40))
            .collect();
        let back: Vec<f64> = serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
        assert_eq!(content_sha(&v), content_sha(&back));
        let j: serde_json::Value =
            serde_json::from_str(&serde_json::to_string(&v).unwrap()).unwrap();
        assert_eq!(content_sha(&v), content_sha(&j));
    }
}
