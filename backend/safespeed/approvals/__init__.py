"""Submissions to the inspection body, approvals with their numbers, revocation, public verification
and the audit log of every state change."""
