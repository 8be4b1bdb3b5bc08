-- The node (a process's stable identity, `serve --node-id`) whose worker holds a running job's lease: a
-- node restarted after a crash requeues at once the jobs its previous life held, instead of waiting for
-- their leases to expire.
ALTER TABLE jobs ADD COLUMN lease_node TEXT;
