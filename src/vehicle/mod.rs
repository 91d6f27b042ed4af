//! The tracked-vehicle stage: load cases from the vehicle and its motors (the paper's
//! Eqs. (1)–(7), Table 3) and the coupling judgement (Table 5, Fig. 9, Table 6, section 3.4).

pub mod coupling;
pub mod motor;
pub mod steering;
