#ifndef SODNF_CORE_SELECT_H
#define SODNF_CORE_SELECT_H
/* Private to src/core: order statistics without sorting or allocating. */

/* The k-th smallest of a[0..n-1] (0-based, 0 <= k < n), a reordered in
 * place: a[0..k-1] end up no larger than it, a[k+1..] no smaller
 * (Hoare's selection; expected O(n)). */
double sodnf_select_kth(double *a, int n, int k);

#endif
