#!/bin/sh
# Writes fuzz/yaml.dict, the libFuzzer dictionary of the YAML fuzz targets (docs/fuzzing.md):
# the string literals of the YAML parsers (the keys and the values they accept) and a few
# YAML tokens. Run it from anywhere after the parsers change; commit the result.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
{
  echo "# Keys and values the YAML parsers know (string literals of the parsers' sources), for"
  echo "# libFuzzer's -dict. Made by tools/make_fuzz_dict.sh."
  cat app/scenario/*.cc vehicles/*.cc faults/*.cc hil/link_config.cc realtime/*.cc render/snapshot*.cc \
      engine/sim/metrics.cc engine/config/config_node.cc autopilot/ardupilot/ardupilot_config.cc \
      app/campaign_plan.cc |
    grep -oE '"[a-z][a-z0-9_]{1,30}"' | LC_ALL=C sort -u | sed 's/^/kw=/'
  for token in '{' '}' '[' ']' ': ' '- ' '&a' '*a' '!!str' '.inf' '.nan' '1e308' '-0'; do
    printf 'kw="%s"\n' "$token"
  done
} > fuzz/yaml.dict
