#!/usr/bin/env bash
# apply_renames.sh — applies the rename table (lib/models/renames.tsv, docs/names.md) to a
# source tree: lib, server, clients (the dashboard and the Python client too), idl, tests,
# docs, deploy and README.md. Idempotent: a second run changes nothing.
#
# Usage: tools/apply_renames.sh [--check] [ROOT]
#   ROOT     the tree (default: the one this script sits in)
#   --check  change nothing; list the files a run would change and exit 1 if there are any
#
# How each row is applied (the `scope` column of the table):
#   *          the old name is replaced as a whole word (letters, digits and '_' on neither
#              side) in every file. Model names are long and unit-suffixed, so a whole word is
#              that quantity and nothing else; docs/names.md lists the ones that needed a look.
#   file list  a generic name (nibble's `duration_s` beside the request's output.duration_s):
#              replaced only in those files, and there not after '.' or '->' (a C member
#              opt->duration_s, the run option output.duration_s).
# Left alone: the table itself, tools/, docs/names.md (it quotes old names), the README's
# "Changes" list (between its BEGIN/END RENAMES markers; tools/renames_changes.sh writes it),
# files holding the line "apply_renames: leave this file" (tests that send old names on
# purpose), package-lock.json, node_modules, build trees and .git.
#
# Code that builds names from pieces cannot be reached by words: chain.c's per-side macros
# ("lh_" nm) are rewritten by the two patterns in `code_edits` below, which match only the old
# form. After a run, the script prints any old name still found as a whole word (outside the
# files left alone), so a name built some other way is not missed; tests/cli/renames.sh checks
# that every row's old name has gone from `steerlab describe` once the new one is there.
set -euo pipefail
check=0
if [[ ${1:-} == --check ]]; then check=1; shift; fi
root=$(cd "${1:-$(dirname "$0")/..}" && pwd)
table=$root/lib/models/renames.tsv
[[ -f $table ]] || { echo "apply_renames: no $table" >&2; exit 2; }
command -v perl >/dev/null || { echo "apply_renames: perl is required" >&2; exit 2; }

cd "$root"
# Every text file in the scope, relative paths, sorted (so runs are reproducible).
mapfile -t files < <(find lib server clients idl tests docs deploy README.md \
    \( -name node_modules -o -name .git -o -name 'build*' -o -name __pycache__ \) -prune -o \
    -type f ! -name package-lock.json ! -name renames.tsv ! -path docs/names.md -print 2>/dev/null |
    LC_ALL=C sort)
((${#files[@]})) || { echo "apply_renames: no files under $root" >&2; exit 2; }

printf '%s\n' "${files[@]}" | CHECK=$check TABLE=$table perl -e '
use strict; use warnings;
my $check = $ENV{CHECK};
# ---- the table ----
my (%word, @scoped);   # old => new (scope *); [old, new, {file => 1}]
open my $t, "<", $ENV{TABLE} or die "apply_renames: $ENV{TABLE}: $!\n";
while (<$t>) {
    chomp;
    next if /^#/ || /^\s*$/;
    my ($model, $kind, $old, $new, $scope) = split /\t/;
    die "apply_renames: malformed row: $_\n" unless defined $scope && $old =~ /^\w+$/ && $new =~ /^\w+$/;
    if ($scope eq "*") {
        die "apply_renames: $old renamed both $word{$old} and $new; give one a file scope\n"
            if exists $word{$old} && $word{$old} ne $new;
        $word{$old} = $new;
    } else {
        push @scoped, [$old, $new, { map { $_ => 1 } split / +/, $scope }];
    }
}
close $t;
my $alt = join "|", map { quotemeta } sort { length $b <=> length $a } keys %word;
my $re = qr/\b($alt)\b/;

# ---- code that builds names from pieces (old form only; idempotent) ----
sub code_edits {
    my ($file, $s) = @_;
    return $s unless $file eq "lib/models/chain.c";
    # HP(side, blk, "part_x_mm", ...) with "lh_" nm  ->  HP(side, blk, "part", "x", ...) with
    # nm "_left_" ax "_mm": the side goes before the axis (docs/names.md rule 2).
    # (Both parts or neither: a chain.c whose macro no longer reads so is left for a hand edit,
    # and the report at the end names it.)
    if ($s =~ /side == P_LH \? "lh_" nm : "rh_" nm, "mm", SL_REAL, def, lo, hi, NULL, \\\n\s+"geometry", doc\}/ &&
        $s =~ s/#define HP\(side, blk, nm, def, lo, hi, doc\)/#define HP(side, blk, nm, ax, def, lo, hi, doc)/) {
        $s =~ s/side == P_LH \? "lh_" nm : "rh_" nm, "mm", SL_REAL, def, lo, hi, NULL, \\\n(\s+)"geometry", doc\}/side == P_LH ? nm "_left_" ax "_mm" : nm "_right_" ax "_mm", \\\n$1"mm", SL_REAL, def, lo, hi, NULL, "geometry", doc}/;
        $s =~ s/HP\(side, (H_\w+), "(\w+?)_([xyz])_mm"/my ($h, $p, $a) = ($1, $2, $3); $p =~ s{^tierod}{tie_rod}; "HP(side, $h, \"$p\", \"$a\""/ge;
    }
    # LOADS(base, "lh_", ...) with pre "fy_n"  ->  LOADS(base, "left", ...) with "fy_" side "_n".
    if ($s =~ s/#define LOADS\(base, pre, fz, fy\)/#define LOADS(base, side, fz, fy)/) {
        $s =~ s/pre "(\w+)_(nm|n)"/"$1_" side "_$2"/g;
        $s =~ s/LOADS\((\w+), "lh_",/LOADS($1, "left",/g;
        $s =~ s/LOADS\((\w+), "rh_",/LOADS($1, "right",/g;
    }
    return $s;
}

sub words {
    my ($file, $s) = @_;
    $s =~ s/$re/$word{$1}/g if $alt ne "";
    for my $r (@scoped) {
        my ($old, $new, $in) = @$r;
        next unless $in->{$file};
        $s =~ s/(?<![.\w])(?<!->)\b\Q$old\E\b/$new/g;
    }
    return $s;
}

my ($changed, @left) = (0);
while (my $file = <STDIN>) {
    chomp $file;
    open my $fh, "<:raw", $file or die "apply_renames: $file: $!\n";
    local $/; my $s = <$fh>; close $fh;
    next if $s =~ /\0/;                                  # binary
    next if $s =~ /apply_renames: leave this file/;
    my $new;
    if ($file eq "README.md" && $s =~ /\A(.*?)(<!-- BEGIN RENAMES.*?<!-- END RENAMES -->)(.*)\z/s) {
        my ($a, $keep, $b) = ($1, $2, $3);
        $new = words($file, $a) . $keep . words($file, $b);
    } else {
        $new = words($file, code_edits($file, $s));
    }
    if ($new ne $s) {
        $changed++;
        print(($check ? "would change " : "changed ") . "$file\n");
        unless ($check) {
            open my $out, ">:raw", $file or die "apply_renames: $file: $!\n";
            print $out $new; close $out or die "apply_renames: $file: $!\n";
        }
    }
    my $after = $new;
    $after =~ s/<!-- BEGIN RENAMES.*?<!-- END RENAMES -->//s if $file eq "README.md";
    push @left, "$file: $1" while $alt ne "" && $after =~ /$re/g;
    push @left, "$file: a per-side macro still builds \"lh_\"/\"rh_\" names"
        if $file eq "lib/models/chain.c" && $after =~ /"(lh|rh)_"/;
}
print "apply_renames: " . ($check ? "$changed file(s) would change" : "$changed file(s) changed") . "\n";
if (!$check && @left) {
    my %seen; @left = grep { !$seen{$_}++ } @left;
    print "apply_renames: old names still present (built from pieces? rename by hand):\n";
    print "  $_\n" for @left;
    exit 3;
}
exit($check && $changed ? 1 : 0);
'
