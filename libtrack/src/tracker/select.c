/* Partial selection of the MP cheapest candidates. Quickselect is O(n) on average and needs
 * no memory; the order key (cost, cell) is total, so the kept set does not depend on the
 * order candidates were produced in. */
#include "tracker_int.h"

static int prv_less(const trk_prv_entry_t *a, const trk_prv_entry_t *b)
{
    return a->cost < b->cost || (a->cost == b->cost && a->cell < b->cell);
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
        /* Median of three against sorted or constant runs. */
        if (prv_less(&a[mid], &a[lo])) prv_swap(&a[mid], &a[lo]);
        if (prv_less(&a[hi], &a[lo])) prv_swap(&a[hi], &a[lo]);
        if (prv_less(&a[hi], &a[mid])) prv_swap(&a[hi], &a[mid]);
        prv_swap(&a[mid], &a[hi]);
        store = lo;
        for (i = lo; i < hi; i++) {
            if (prv_less(&a[i], &a[hi])) {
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
