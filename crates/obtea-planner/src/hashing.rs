//! The hash of a packed bit set (a condition or a state as `u64` words), shared by the
//! backward search's condition table and the forward A*'s state table.

#[inline]
pub(crate) fn hash_words(words: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &w in words {
        h = (h.rotate_left(5) ^ w).wrapping_mul(0x5851_f42d_4c95_7f2d);
    }
    h ^ (h >> 29)
}
