//! Hill-type musculotendon actuator (chapter section 2).
