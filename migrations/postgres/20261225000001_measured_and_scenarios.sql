-- Which assessments count (issue "one exposure record"): a what-if is a *scenario* of its baseline and never
-- a measurement; a recording's current assessment is its newest done *measured* one (supersession is derived
-- from the rows, not stored, so deleting the current one makes the previous current again by itself).
ALTER TABLE assessments ADD COLUMN kind TEXT NOT NULL DEFAULT 'measured'
    CHECK (kind IN ('measured', 'scenario'));
ALTER TABLE assessments ADD COLUMN baseline_assessment_id UUID;
UPDATE assessments SET kind = 'scenario',
    baseline_assessment_id = (request::jsonb -> 'what_if' ->> 'baseline_assessment_id')::uuid
WHERE request::jsonb ? 'what_if';
CREATE INDEX assessments_recording_kind ON assessments (recording_id, kind, id);
CREATE INDEX assessments_baseline ON assessments (baseline_assessment_id);

-- Where `measured_at` came from: 'request' (the upload's label or a PATCH), 'file' (the first sample's
-- absolute time), NULL when there is none.
ALTER TABLE recordings ADD COLUMN measured_at_source TEXT
    CHECK (measured_at_source IN ('request', 'file'));
UPDATE recordings SET measured_at_source = 'request' WHERE measured_at IS NOT NULL;
