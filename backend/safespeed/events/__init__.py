"""Events out: a durable outbox of what changed (submissions, approvals, charts, recordings), written in
the same transaction as the change; organisation webhooks signed per the Standard Webhooks
specification and delivered at least once from that outbox; and a pull feed of the same payloads.

A leaf domain: other domains call `service.emit` (or `service.recording_added`); this package imports
none of them, so there is no import cycle."""
