//! The upload bridge: body chunks from the async side flow through a bounded channel into the decoder on a
//! thread of its own (so a 1 GB upload is parsed while it arrives, never held whole), hashed on the way for
//! `Idempotency-Key`, and refused past the size limit. The decoder thread is the upload's, not one of
//! tokio's blocking pool: an upload whose client stalls holds its thread as long as it lasts, and the pool
//! is what the blob store's file I/O needs to load recordings for the assessments. The number of such
//! threads is the number of uploads in progress, which [`super::upload_slots`] bounds.

use super::error::ApiError;
use crate::pipeline;
use axum::body::Bytes;
use sha2::{Digest, Sha256};
use spinedose_core::ingest::{Decoded, IngestError, IngestOptions};
use std::io::Read;
use tokio::sync::{mpsc, oneshot};

/// A blocking `Read` over body chunks sent from the async side.
struct ChannelReader {
    rx: mpsc::Receiver<Bytes>,
    current: Bytes,
}

impl Read for ChannelReader {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        while self.current.is_empty() {
            match self.rx.blocking_recv() {
                Some(b) => self.current = b,
                None => return Ok(0),
            }
        }
        let n = buf.len().min(self.current.len());
        buf[..n].copy_from_slice(&self.current[..n]);
        self.current = self.current.slice(n..);
        Ok(n)
    }
}

/// The body went past the upload limit.
#[derive(Debug)]
pub struct TooLarge;

/// The decoder running on its own thread, fed chunk by chunk.
pub struct Feeder {
    tx: Option<mpsc::Sender<Bytes>>,
    task: oneshot::Receiver<Result<Decoded, IngestError>>,
    hasher: Sha256,
    bytes: usize,
    limit: usize,
}

impl Feeder {
    pub fn start(options: IngestOptions, limit: usize) -> Result<Self, ApiError> {
        let (tx, rx) = mpsc::channel::<Bytes>(8);
        let (done, task) = oneshot::channel();
        std::thread::Builder::new()
            .name("spinedose-upload".into())
            .spawn(move || {
                let mut reader = ChannelReader {
                    rx,
                    current: Bytes::new(),
                };
                let decoded = pipeline::decode(&mut reader, &options).inspect(|_| {
                    // Read to the end so the async side's hash covers the whole body.
                    let _ = std::io::copy(&mut reader, &mut std::io::sink());
                });
                let _ = done.send(decoded);
            })
            .map_err(|e| ApiError::Internal(format!("cannot start the decoder thread: {e}")))?;
        Ok(Self {
            tx: Some(tx),
            task,
            hasher: Sha256::new(),
            bytes: 0,
            limit,
        })
    }

    pub async fn feed(&mut self, chunk: Bytes) -> Result<(), TooLarge> {
        self.bytes += chunk.len();
        if self.bytes > self.limit {
            self.tx = None;
            return Err(TooLarge);
        }
        self.hasher.update(&chunk);
        if let Some(tx) = &self.tx
            && tx.send(chunk).await.is_err()
        {
            // The decoder stopped (a located error): drop the rest of the body.
            self.tx = None;
        }
        Ok(())
    }

    /// The decoded recording and the SHA-256 (hex) of the body.
    pub async fn finish(mut self) -> Result<(Decoded, String), ApiError> {
        self.tx = None;
        let decoded = self
            .task
            .await
            .map_err(|e| ApiError::Internal(format!("decoder thread: {e}")))??;
        Ok((decoded, hex::encode(self.hasher.finalize())))
    }
}
