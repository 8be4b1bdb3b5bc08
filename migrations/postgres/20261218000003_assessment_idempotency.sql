-- Idempotency-Key on POST /api/v1/assessments: a retried submission returns the first assessment.
CREATE TABLE assessment_idempotency_keys (
    tenant         TEXT NOT NULL,
    key            TEXT NOT NULL,
    -- SHA-256 of the recording id and the normalised request: "the same body".
    request_sha256 TEXT NOT NULL,
    assessment_id  UUID NOT NULL REFERENCES assessments (id) ON DELETE CASCADE,
    created_at     TIMESTAMPTZ NOT NULL,
    PRIMARY KEY (tenant, key)
);
CREATE INDEX assessment_idempotency_keys_assessment ON assessment_idempotency_keys (assessment_id);
