/* The importers' JSON reader: hand-worked documents, every escape, and
 * the refusals. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/offline/json.h"

static sodnf_json_t *parse(const char *s, char *err)
{
    return sodnf_json_parse(s, strlen(s), err, 256);
}

static void test_values(void **state)
{
    (void)state;
    char err[256];
    sodnf_json_t *d = parse("\xEF\xBB\xBF {\"a\": [1, -2.5e2, 0.125, true, false, null],\n"
                            " \"b\": {\"c\": \"x\\ny\\u00e9\\ud83d\\ude00\"}, \"A\": 7}",
                            err);
    assert_non_null(d);
    assert_int_equal(sodnf_json_type(d, 0), SODNF_JSON_OBJECT);
    assert_int_equal(sodnf_json_count(d, 0), 3);
    int a = sodnf_json_get(d, 0, "a"); /* keys are case-sensitive: "A" is another */
    assert_int_equal(sodnf_json_type(d, a), SODNF_JSON_ARRAY);
    assert_int_equal(sodnf_json_count(d, a), 6);
    double want[] = {1, -250, 0.125};
    int types[] = {SODNF_JSON_NUMBER, SODNF_JSON_NUMBER, SODNF_JSON_NUMBER,
                   SODNF_JSON_TRUE,   SODNF_JSON_FALSE,  SODNF_JSON_NULL};
    int k = 0;
    for (int e = sodnf_json_first(d, a); e >= 0; e = sodnf_json_next(d, e), k++) {
        assert_int_equal(sodnf_json_type(d, e), types[k]);
        if (k < 3)
            assert_true(sodnf_json_number(d, e) == want[k]);
        assert_null(sodnf_json_key(d, e));
    }
    assert_int_equal(k, 6);
    int b = sodnf_json_get(d, 0, "b");
    assert_int_equal(sodnf_json_line(d, b), 2);
    int c = sodnf_json_get(d, b, "c");
    /* \n, e-acute as two UTF-8 bytes, U+1F600 from a surrogate pair */
    assert_string_equal(sodnf_json_string(d, c), "x\ny\xC3\xA9\xF0\x9F\x98\x80");
    assert_int_equal(sodnf_json_strlen(d, c), 9);
    assert_string_equal(sodnf_json_key(d, c), "c");
    assert_int_equal(sodnf_json_get(d, b, "missing"), -1);
    assert_int_equal(sodnf_json_get(d, a, "a"), -1); /* not an object */
    assert_true(isnan(sodnf_json_number(d, c)));
    assert_null(sodnf_json_string(d, a));
    assert_int_equal(sodnf_json_type(d, 999), -1);
    sodnf_json_destroy(d);

    d = parse("[]", err);
    assert_non_null(d);
    assert_int_equal(sodnf_json_count(d, 0), 0);
    assert_int_equal(sodnf_json_first(d, 0), -1);
    sodnf_json_destroy(d);
    d = parse("\"a\\u0000b\"", err); /* a NUL inside: the length says so */
    assert_non_null(d);
    assert_int_equal(sodnf_json_strlen(d, 0), 3);
    sodnf_json_destroy(d);
}

static void test_refusals(void **state)
{
    (void)state;
    static const struct {
        const char *text, *says;
    } bad[] = {
        {"", "ends where a value"},
        {"{\"a\" 1}", "':' expected"},
        {"[1 2]", "',' or ']'"},
        {"[1,]", "not a value"},
        {"{\"a\":1,}", "quoted key"},
        {"\"abc", "not closed"},
        {"\"a\tb\"", "control character"},
        {"\"\\x\"", "unknown escape"},
        {"\"\\u12\"", "four hex"},
        {"\"\\ud800\"", "surrogate"},
        {"01", "more text"},
        {"1.", "decimal point"},
        {"1e", "exponent"},
        {"tru", "not a value"},
        {"NaN", "not a value"},
        {"[1] x", "more text"},
        {"{\"a\":\n  [1, }", "line 2, column 7"},
        /* a key twice in one object (which value is meant?), however deep */
        {"{\"a\": 1, \"b\": 2, \"a\": 3}", "key \"a\" given twice in one object"},
        {"[{\"x\": {\"k\": 1,\n \"k\": 1}}]", "line 2: key \"k\" given twice"},
    };
    char err[256];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = 0;
        sodnf_json_t *d = parse(bad[i].text, err);
        if (d || !strstr(err, bad[i].says))
            fail_msg("'%s': %s (want '%s')", bad[i].text, d ? "accepted" : err, bad[i].says);
    }
    /* nesting is bounded, not followed into the stack */
    char deep[200];
    memset(deep, '[', 100);
    memset(deep + 100, ']', 99);
    deep[199] = 0;
    assert_null(parse(deep, err));
    assert_non_null(strstr(err, "nested deeper"));
    char ok[130];
    memset(ok, '[', 64);
    memset(ok + 64, ']', 64);
    ok[128] = 0;
    sodnf_json_t *d = parse(ok, err);
    assert_non_null(d);
    sodnf_json_destroy(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests_name("json", tests, NULL, NULL);
}
