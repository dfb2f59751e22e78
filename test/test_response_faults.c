/* The response under injected allocation failures (lib/common/alloc.c):
 * a sweep whose run failed reports it, with the run's own status and
 * message, even when the same run would succeed if repeated (a transient
 * failure).  The hook vivp_alloc_fail_at is internal, so this program
 * links libviv.a (Makefile, "Tests linked against libviv.a"). */
#include <math.h>

#include "testutil.h"

#include "common/internal.h"
#include "viv.h"

/* The log callback of the sweep: turns the injection off, so that from
 * here on every allocation succeeds, as after a transient shortage. */
static void heal(int level, const char *message, void *user)
{
    (void)level, (void)message;
    vivp_alloc_fail_at(0);
    ++*(int *)user;
}

/* For every allocation the sweep makes, fail it (and the later ones, until
 * the first failed row is logged): the call then returns VIV_ENOMEM with an
 * "out of memory" message and NaN rows, or succeeds with no NaN row; never
 * 0 with a NaN row.  One thread and two, whose first failure is the same. */
static void test_sweep_reports_a_transient_allocation_failure(void **state)
{
    (void)state;
    viv_model *m = NULL;
    viv_response *r = NULL;
    assert_int_equal(viv_model_new(&m), VIV_OK);
    assert_int_equal(viv_response_new(&r), VIV_OK);
    assert_int_equal(viv_response_set_times(r, 4, 4), VIV_OK); /* ~1500 window steps */
    double ur[3] = {6.4, 5, 7}, out[3 * VIV_NMEASURES];
    for (int threads = 1; threads <= 2; threads++) {
        assert_int_equal(viv_response_set_threads(r, threads), VIV_OK);
        int failed = 0, healed = 0, logged = 0;
        for (long n = 1; n < 200; n++) {
            assert_int_equal(viv_response_set_log(r, heal, &logged), VIV_OK);
            memset(out, 0, sizeof out); /* a failed set-up leaves it as it was */
            vivp_alloc_fail_at(n);
            int rc = viv_response_sweep(r, m, ur, 3, out);
            long counted = vivp_alloc_fail_at(0);
            int nan_rows = 0;
            for (int i = 0; i < 3; i++)
                nan_rows += isnan(out[i * VIV_NMEASURES]) != 0;
            if (rc == VIV_OK) {
                assert_int_equal(nan_rows, 0);
                if (counted < n)
                    break; /* no allocation left to fail */
                continue;
            }
            assert_int_equal(rc, VIV_ENOMEM);
            assert_non_null(strstr(viv_response_errmsg(r), "out of memory"));
            failed++;
            healed += nan_rows > 0;
        }
        assert_true(failed > 0);
        assert_true(healed > 0); /* some failures hit a run, not the set-up */
    }
    viv_response_free(r);
    viv_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sweep_reports_a_transient_allocation_failure),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
