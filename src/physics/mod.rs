//! Balloon physics: drag coefficient, canopy and gas, thermal model, solar position, descent.

pub mod descent;
