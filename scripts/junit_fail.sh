#!/bin/bash
# junit_fail.sh FILE SUITE MESSAGE: writes a JUnit file with one failed case, for a test step that
# failed before it could write its own results (so the summariser still counts the failure).
set -eo pipefail
mkdir -p "$(dirname "$1")"
msg=$(printf '%s' "$3" | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g')
cat > "$1" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<testsuite name="$2" tests="1" failures="1">
  <testcase classname="$2" name="step_completes"><failure message="$msg"/></testcase>
</testsuite>
XML
