-- The audit trail of each tenant (README "Audit trail"): who (the API key's id; NULL for the command line)
-- did what (action) to which row (its id) when. Never a label: operator and vehicle labels are health data.
CREATE TABLE audit_events (
    id            TEXT PRIMARY KEY NOT NULL,
    tenant        TEXT NOT NULL,
    at            TEXT NOT NULL,
    actor_key_id  TEXT,
    action        TEXT NOT NULL,
    target_id     TEXT NOT NULL
);
CREATE INDEX audit_events_tenant ON audit_events (tenant, id);
