//! What the searches know before they search: reachability (h¹, h² mutexes) and h_max
//! (`reach`), and the LM-cut heuristic (`lmcut`, over a radix heap) the forward A* uses.

pub(crate) mod lmcut;
pub(crate) mod radix;
pub(crate) mod reach;
