/* Partial selection of the MP cheapest candidates. Quickselect is O(n) on average and needs
 * no memory; the order key (cost, cell) is total, so the kept set does not depend on the
 * order candidates were produced in. */
#include <string.h>
#include "tracker_int.h"

/* The key (cost, cell) as one unsigned 64-bit number: the cost's bit pattern above the cell.
 * Costs are >= +0 and not NaN (tracker_int.h, trk_prv_entry_t), so comparing keys is comparing
 * (cost, cell) lexicographically, with one comparison instead of two and a branch. */
static uint64_t prv_key(const trk_prv_entry_t *e)
{
#if defined(__BYTE_ORDER__) && defined(__ORDER_LITTLE_ENDIAN__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    uint64_t k;
    memcpy(&k, e, sizeof(k)); /* cell in the low word, cost in the high word */
    return k;
#else
    uint32_t c;
    memcpy(&c, &e->cost, sizeof(c));
    return ((uint64_t)c << 32) | e->cell;
#endif
}

static void prv_swap(trk_prv_entry_t *a, trk_prv_entry_t *b)
{
    trk_prv_entry_t t = *a;
    *a = *b;
    *b = t;
}

void trk_prv_select(trk_prv_entry_t *a, uint32_t n, uint32_t k)
{
    uint32_t lo = 0, hi;
    if (k == 0 || k >= n) {
        return;
    }
    hi = n - 1;
    /* Invariant: the k-th smallest (index k-1) lies in [lo, hi]. */
    while (lo < hi) {
        uint32_t mid = lo + (hi - lo) / 2, i, store;
        uint64_t pivot;
        /* Median of three against sorted or constant runs. */
        if (prv_key(&a[mid]) < prv_key(&a[lo]))
            prv_swap(&a[mid], &a[lo]);
        if (prv_key(&a[hi]) < prv_key(&a[lo]))
            prv_swap(&a[hi], &a[lo]);
        if (prv_key(&a[hi]) < prv_key(&a[mid]))
            prv_swap(&a[hi], &a[mid]);
        prv_swap(&a[mid], &a[hi]);
        pivot = prv_key(&a[hi]);
        store = lo;
        for (i = lo; i < hi; i++) {
            if (prv_key(&a[i]) < pivot) {
                prv_swap(&a[i], &a[store]);
                store++;
            }
        }
        prv_swap(&a[store], &a[hi]);
        if (store == k - 1) {
            return;
        }
        if (store > k - 1) {
            hi = store - 1;
        } else {
            lo = store + 1;
        }
    }
}
