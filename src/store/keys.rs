use super::{Store, StoreError, now_rfc3339};

fn new_id() -> String {
    uuid::Uuid::now_v7().to_string()
}
use sha2::{Digest, Sha256};

/// An API key as listed (never the key itself: only its hash is stored).
#[derive(Clone, Debug, serde::Serialize)]
pub struct KeyInfo {
    pub id: String,
    pub tenant: String,
    /// The first characters of the key, to recognise it.
    pub prefix: String,
    pub created_at: String,
    pub revoked_at: Option<String>,
}

/// SHA-256 of the key, hex: what the database holds and what a request's key is compared by.
pub fn hash_key(key: &str) -> String {
    hex::encode(Sha256::digest(key.as_bytes()))
}

fn generate_key() -> String {
    let bytes: [u8; 32] = rand::random();
    format!("sd_{}", hex::encode(bytes))
}

impl Store {
    /// Creates a key for `tenant`; returns its row and the key (shown once).
    pub async fn create_key(&self, tenant: &str) -> Result<(KeyInfo, String), StoreError> {
        let key = generate_key();
        let info = KeyInfo {
            id: new_id(),
            tenant: tenant.to_owned(),
            prefix: key.chars().take(10).collect(),
            created_at: now_rfc3339(),
            revoked_at: None,
        };
        sqlx::query(
            "INSERT INTO api_keys (id, tenant, key_sha256, prefix, created_at) VALUES ($1, $2, $3, $4, $5)",
        )
        .bind(&info.id)
        .bind(&info.tenant)
        .bind(hash_key(&key))
        .bind(&info.prefix)
        .bind(&info.created_at)
        .execute(self.pool())
        .await?;
        Ok((info, key))
    }

    pub async fn list_keys(&self) -> Result<Vec<KeyInfo>, StoreError> {
        let rows: Vec<(String, String, String, String, Option<String>)> = sqlx::query_as(
            "SELECT id, tenant, prefix, created_at, revoked_at FROM api_keys ORDER BY id",
        )
        .fetch_all(self.pool())
        .await?;
        Ok(rows
            .into_iter()
            .map(|(id, tenant, prefix, created_at, revoked_at)| KeyInfo {
                id,
                tenant,
                prefix,
                created_at,
                revoked_at,
            })
            .collect())
    }

    /// Revokes a key; false when no such (unrevoked) key exists.
    pub async fn revoke_key(&self, id: &str) -> Result<bool, StoreError> {
        let done =
            sqlx::query("UPDATE api_keys SET revoked_at = $1 WHERE id = $2 AND revoked_at IS NULL")
                .bind(now_rfc3339())
                .bind(id)
                .execute(self.pool())
                .await?;
        Ok(done.rows_affected() == 1)
    }

    /// The tenant of an unrevoked key, or None.
    pub async fn tenant_for_key(&self, key: &str) -> Result<Option<String>, StoreError> {
        Ok(sqlx::query_scalar(
            "SELECT tenant FROM api_keys WHERE key_sha256 = $1 AND revoked_at IS NULL",
        )
        .bind(hash_key(key))
        .fetch_optional(self.pool())
        .await?)
    }

    /// On an empty key table, creates the `default` tenant's first key (in one write transaction, so two
    /// processes starting at once do not both create one).
    pub async fn create_initial_key(&self) -> Result<Option<String>, StoreError> {
        let mut tx = self.begin_immediate().await?;
        let count: i64 = sqlx::query_scalar("SELECT COUNT(*) FROM api_keys")
            .fetch_one(&mut *tx)
            .await?;
        if count > 0 {
            return Ok(None);
        }
        let key = generate_key();
        sqlx::query(
            "INSERT INTO api_keys (id, tenant, key_sha256, prefix, created_at) VALUES ($1, $2, $3, $4, $5)",
        )
        .bind(new_id())
        .bind("default")
        .bind(hash_key(&key))
        .bind(key.chars().take(10).collect::<String>())
        .bind(now_rfc3339())
        .execute(&mut *tx)
        .await?;
        tx.commit().await?;
        Ok(Some(key))
    }
}
