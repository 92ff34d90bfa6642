//! The bridge model: spans, the modal blocks their dynamics is made of, viaducts of spans, and
//! the road profile on their deck.
//!
//! Nothing here knows about vehicles: a block is driven by point forces at positions, and the
//! profile is an elevation along the road.

pub mod block;
pub mod deck;
pub mod girder;
pub mod girder_cache;
pub mod modal_file;
pub mod modes;
pub mod profile;
pub mod recent;
pub mod span;
pub mod viaduct;
