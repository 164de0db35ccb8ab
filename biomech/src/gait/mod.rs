//! The 8-degree-of-freedom gait model of the chapter's section 4 (after Yamaguchi & Zajac 1990).
pub mod muscles;
