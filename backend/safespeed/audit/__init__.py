"""The audit log: who changed what, when, with the state before and after. The lowest domain: every
other domain records into it, and it imports none of them (the actor is anything shaped like a
principal, see service.Actor)."""
