//! Tibia stress post-processor (chapter section 4.1).
