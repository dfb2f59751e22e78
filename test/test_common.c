/* viv/common.h: versions and status names. */
#include <stdio.h>

#include <viv.h>

#include "testutil.h"

/* The library that runs is the one these headers describe. */
static void test_version_number_matches_headers(void **state)
{
    (void)state;
    assert_int_equal(viv_version_number(), VIV_VERSION_NUMBER);
    /* docs/conventions.md: MAJOR * 10000 + MINOR * 100 + PATCH. */
    assert_int_equal(VIV_VERSION_NUMBER,
                     VIV_VERSION_MAJOR * 10000 + VIV_VERSION_MINOR * 100 + VIV_VERSION_PATCH);
}

static void test_version_string_is_major_minor_patch(void **state)
{
    (void)state;
    char want[32];
    snprintf(want, sizeof want, "%d.%d.%d", VIV_VERSION_MAJOR, VIV_VERSION_MINOR,
             VIV_VERSION_PATCH);
    assert_string_equal(viv_version_string(), want);
}

/* The status numbers are part of the ABI (common.h): fixed values, each named. */
static void test_status_codes_have_fixed_numbers_and_names(void **state)
{
    (void)state;
    static const struct {
        int code, number;
        const char *word; /* a word the name must contain */
    } table[] = {
        {VIV_STOPPED, 1, "stop"},
        {VIV_OK, 0, ""},           {VIV_EINVAL, -1, "invalid"},  {VIV_ENOMEM, -2, "memory"},
        {VIV_ESTEP, -3, "step"},   {VIV_EMAXSTEPS, -4, "step"},  {VIV_ENONFINITE, -5, ""},
        {VIV_ECALLBACK, -6, "callback"}, {VIV_EIO, -7, ""},      {VIV_EFORMAT, -8, ""},
        {VIV_EBUDGET, -9, ""},     {VIV_ESTATE, -10, "state"},  {VIV_ENOTIMPL, -11, ""},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++) {
        assert_int_equal(table[i].code, table[i].number);
        const char *name = viv_strerror(table[i].code);
        assert_non_null(name);
        assert_true(strlen(name) > 0);
        assert_string_not_equal(name, "unknown error");
        assert_non_null(strstr(name, table[i].word));
        for (size_t j = 0; j < i; j++) /* distinct names */
            assert_string_not_equal(name, viv_strerror(table[j].code));
    }
}

static void test_unknown_status_is_unknown_error(void **state)
{
    (void)state;
    assert_string_equal(viv_strerror(-12), "unknown error");
    assert_string_equal(viv_strerror(2), "unknown error");
    assert_string_equal(viv_strerror(-2147483647 - 1), "unknown error");
}

/* common.h: the module-specific "stopped" codes are the one positive VIV_STOPPED. */
static void test_stopped_codes_are_viv_stopped(void **state)
{
    (void)state;
    assert_int_equal(VIV_STOPPED, 1);
    assert_int_equal(VIV_INTEGRATOR_STOPPED, VIV_STOPPED);
    assert_int_equal(VIV_MCMC_STOPPED, VIV_STOPPED);
    assert_non_null(strstr(viv_strerror(VIV_STOPPED), "stopped"));
}

/* A failing call records its message in the thread's last error. */
static void test_failing_call_sets_last_errmsg(void **state)
{
    (void)state;
    assert_non_null(viv_last_errmsg());
    viv_response *r;
    assert_int_equal(viv_response_new(&r), 0);
    assert_int_equal(viv_response_set_times(r, 10, 20), VIV_EINVAL);
    assert_non_null(strstr(viv_last_errmsg(), "window = 20"));
    assert_string_equal(viv_last_errmsg(), viv_response_errmsg(r));
    viv_response_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_version_number_matches_headers),
        cmocka_unit_test(test_version_string_is_major_minor_patch),
        cmocka_unit_test(test_status_codes_have_fixed_numbers_and_names),
        cmocka_unit_test(test_unknown_status_is_unknown_error),
        cmocka_unit_test(test_stopped_codes_are_viv_stopped),
        cmocka_unit_test(test_failing_call_sets_last_errmsg),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
