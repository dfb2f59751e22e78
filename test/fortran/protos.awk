# Prototypes as "name ret type,type,..." with canonical types, one per line, from C text
# (the headers, or gfortran -fc-prototypes on include/viv/viv.f90): used by test/fortran.sh.
# A declaration starts at a line "VIV_API ..." (headers) or "<type> viv_..." (gfortran) and
# ends at ";".  Canonical: no const, no names, size_t and long long as long (gfortran writes
# c_size_t and c_long_long as long), arrays as pointers, function pointers as "fn".
function trim(s) { sub(/^[ \t]+/, "", s); sub(/[ \t]+$/, "", s); return s }
function canon(p,    stars, base, arr) {
    p = trim(p)
    if (p == "void" || p == "") return ""
    if (p ~ /viv_log_fn/ || p ~ /\(\*/) return "fn"
    gsub(/(^|[ \t])const([ \t*]|$)/, " ", p)
    arr = (p ~ /\[/); if (arr) sub(/\[.*$/, "", p)
    # drop the parameter name: the last identifier, unless the type is all there is
    if (p ~ /[A-Za-z_][A-Za-z0-9_]*[ \t]*(\*[ \t]*)*$/ && p ~ /[ \t*]+[A-Za-z_][A-Za-z0-9_]*$/)
        sub(/[A-Za-z_][A-Za-z0-9_]*$/, "", p)
    if (arr) p = p "*"
    stars = p; gsub(/[^*]/, "", stars)
    base = p; gsub(/\*/, " ", base); base = trim(base); gsub(/[ \t]+/, " ", base)
    if (base == "size_t" || base == "unsigned long long" || base == "long long") base = "long"
    return base stars
}
function emit(d,    op, cl, head, params, n, a, i, out, name, ret) {
    sub(/^VIV_API[ \t]+/, "", d)
    op = index(d, "(")
    cl = length(d); while (substr(d, cl, 1) != ")") cl--
    head = trim(substr(d, 1, op - 1)); params = substr(d, op + 1, cl - op - 1)
    name = head; sub(/^.*[ \t*]/, "", name)
    ret = canon(substr(head, 1, length(head) - length(name)) " x")
    # split at commas outside parentheses (function pointer types)
    n = 0; depth = 0; cur = ""
    for (i = 1; i <= length(params); i++) {
        c = substr(params, i, 1)
        if (c == "(") depth++
        if (c == ")") depth--
        if (c == "," && depth == 0) { a[++n] = cur; cur = ""; continue }
        cur = cur c
    }
    a[++n] = cur
    out = ""
    for (i = 1; i <= n; i++) { t = canon(a[i]); if (t != "") out = out (out == "" ? "" : ",") t }
    print name, (ret == "" ? "void" : ret), (out == "" ? "-" : out)
}
/^VIV_API / || /^[A-Za-z_][A-Za-z0-9_ *]*[ *]viv_[a-z0-9_]+ *\(/ { decl = ""; on = 1 }
on { decl = decl " " $0; if ($0 ~ /;/) { on = 0; gsub(/[ \t]+/, " ", decl); emit(trim(decl)) } }
