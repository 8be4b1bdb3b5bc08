-- The audit trail of each tenant (README "Audit trail"): who (the API key's id; NULL for the command line)
-- did what (action) to which row (its id) when. Never a label: operator and vehicle labels are health data.
CREATE TABLE audit_events (
    id            UUID PRIMARY KEY,
    tenant        TEXT NOT NULL,
    at            TIMESTAMPTZ NOT NULL,
    actor_key_id  UUID,
    action        TEXT NOT NULL,
    target_id     TEXT NOT NULL
);
CREATE INDEX audit_events_tenant ON audit_events (tenant, id);
