use super::postgres::PgDb;
use super::sqlite::SqliteDb;
use super::{Store, StoreError, now};
use crate::ids::KeyId;
use crate::timestamp::Timestamp;
use async_trait::async_trait;
use sha2::{Digest, Sha256};

/// An API key as listed (never the key itself: only its hash is stored).
#[derive(Clone, Debug, serde::Serialize, sqlx::FromRow)]
pub struct KeyInfo {
    pub id: KeyId,
    pub tenant: String,
    /// The first characters of the key, to recognise it.
    pub prefix: String,
    pub created_at: Timestamp,
    pub revoked_at: Option<Timestamp>,
}

/// SHA-256 of the key, hex: what the database holds and what a request's key is compared by.
pub fn hash_key(key: &str) -> String {
    hex::encode(Sha256::digest(key.as_bytes()))
}

fn generate_key() -> String {
    let bytes: [u8; 32] = rand::random();
    format!("sd_{}", hex::encode(bytes))
}

/// A new key for `tenant`: its row and the key (shown once).
fn new_key(tenant: &str) -> (KeyInfo, String) {
    let key = generate_key();
    let info = KeyInfo {
        id: KeyId::new(),
        tenant: tenant.to_owned(),
        prefix: key.chars().take(10).collect(),
        created_at: now(),
        revoked_at: None,
    };
    (info, key)
}

const INSERT_KEY: &str =
    "INSERT INTO api_keys (id, tenant, key_sha256, prefix, created_at) VALUES ($1, $2, $3, $4, $5)";

/// API keys, as rows. Requests go through [`Store::tenant_for_key`], which remembers a found key for the
/// read-cache TTL (see [`super::read_cache`] for how long a revocation elsewhere may take to hold here).
#[async_trait]
pub trait KeyRows {
    /// Creates a key for `tenant`; returns its row and the key (shown once).
    async fn create_key(&self, tenant: &str) -> Result<(KeyInfo, String), StoreError>;

    async fn list_keys(&self) -> Result<Vec<KeyInfo>, StoreError>;

    /// Revokes a key; false when no such (unrevoked) key exists.
    async fn revoke_key(&self, id: &KeyId) -> Result<bool, StoreError>;

    /// The tenant of an unrevoked key, or None.
    async fn tenant_for_key(&self, key: &str) -> Result<Option<String>, StoreError>;

    /// On an empty key table, creates the `default` tenant's first key (in one write transaction, so two
    /// processes starting at once do not both create one).
    async fn create_initial_key(&self) -> Result<Option<String>, StoreError>;
}

macro_rules! key_rows {
    ($backend:ty) => {
        #[async_trait]
        impl KeyRows for $backend {
            async fn create_key(&self, tenant: &str) -> Result<(KeyInfo, String), StoreError> {
                let (info, key) = new_key(tenant);
                sqlx::query(INSERT_KEY)
                    .bind(&info.id)
                    .bind(&info.tenant)
                    .bind(hash_key(&key))
                    .bind(&info.prefix)
                    .bind(info.created_at)
                    .execute(&self.pool)
                    .await?;
                Ok((info, key))
            }

            async fn list_keys(&self) -> Result<Vec<KeyInfo>, StoreError> {
                Ok(sqlx::query_as(
                    "SELECT id, tenant, prefix, created_at, revoked_at FROM api_keys ORDER BY id",
                )
                .fetch_all(&self.pool)
                .await?)
            }

            async fn revoke_key(&self, id: &KeyId) -> Result<bool, StoreError> {
                let done = sqlx::query(
                    "UPDATE api_keys SET revoked_at = $1 WHERE id = $2 AND revoked_at IS NULL",
                )
                .bind(now())
                .bind(id)
                .execute(&self.pool)
                .await?;
                Ok(done.rows_affected() == 1)
            }

            async fn tenant_for_key(&self, key: &str) -> Result<Option<String>, StoreError> {
                Ok(sqlx::query_scalar(
                    "SELECT tenant FROM api_keys WHERE key_sha256 = $1 AND revoked_at IS NULL",
                )
                .bind(hash_key(key))
                .fetch_optional(&self.pool)
                .await?)
            }

            async fn create_initial_key(&self) -> Result<Option<String>, StoreError> {
                let mut tx = self.begin_write().await?;
                Self::lock_key_table(&mut tx).await?;
                let count: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM api_keys")
                    .fetch_one(&mut *tx)
                    .await?;
                if count > 0 {
                    return Ok(None);
                }
                let (info, key) = new_key("default");
                sqlx::query(INSERT_KEY)
                    .bind(&info.id)
                    .bind(&info.tenant)
                    .bind(hash_key(&key))
                    .bind(&info.prefix)
                    .bind(info.created_at)
                    .execute(&mut *tx)
                    .await?;
                tx.commit().await?;
                Ok(Some(key))
            }
        }
    };
}

key_rows!(SqliteDb);
key_rows!(PgDb);

impl Store {
    /// The tenant of an unrevoked key, or None: from this node's key cache when it read the key less than
    /// the TTL ago, else from the database (and then remembered; an unknown key is never remembered).
    pub async fn tenant_for_key(&self, key: &str) -> Result<Option<String>, StoreError> {
        let cache = &self.read_caches().keys;
        if !cache.is_enabled() {
            return self.database().tenant_for_key(key).await;
        }
        let hash: [u8; 32] = Sha256::digest(key.as_bytes()).into();
        let read_at = std::time::Instant::now();
        if let Some(tenant) = cache.get(&hash, read_at) {
            return Ok(Some(tenant));
        }
        let generation = cache.generation();
        let tenant = self.database().tenant_for_key(key).await?;
        if let Some(tenant) = &tenant {
            cache.insert(hash, tenant.clone(), tenant.len() + 32, generation, read_at);
        }
        Ok(tenant)
    }

    /// Revokes a key (see [`KeyRows::revoke_key`]) and forgets every key this node remembers, so the
    /// revocation holds here from the moment it commits.
    pub async fn revoke_key(&self, id: &KeyId) -> Result<bool, StoreError> {
        let revoked = self.database().revoke_key(id).await;
        self.read_caches().keys.clear();
        revoked
    }
}
