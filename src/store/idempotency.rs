//! The idempotency rules. An upload's retry is "the same request" when its content type, query string,
//! body and multipart metadata are byte for byte the same; the key then returns the first recording. An
//! assessment's retry is the same when it names the same recording with the same normalised request (every
//! default written out), so `{}` and the defaults spelled out are one request.

use super::recordings::Idempotency;
use sha2::{Digest, Sha256};

impl Idempotency {
    /// `body_sha256` and `metadata_sha256` are hex SHA-256 of the file and of the metadata part ("" if none).
    pub fn for_upload(
        key: String,
        mime: &str,
        query: &str,
        body_sha256: &str,
        metadata_sha256: &str,
    ) -> Self {
        let request = format!("{mime}\n{query}\n{body_sha256}{metadata_sha256}");
        Self {
            key,
            request_sha256: hex::encode(Sha256::digest(request.as_bytes())),
        }
    }
}

impl Idempotency {
    /// `request_json` is the normalised request as stored.
    pub fn for_assessment(key: String, recording_id: &str, request_json: &str) -> Self {
        let request = format!("{recording_id}\n{request_json}");
        Self {
            key,
            request_sha256: hex::encode(Sha256::digest(request.as_bytes())),
        }
    }
}
