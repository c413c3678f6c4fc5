#!/bin/sh
# Flies SCENARIO with quadsim-fc on the other end of the link, as a user would:
#   fly_with_fc.sh QUADSIM QUADSIM_FC SCENARIO OUT_DIR udp|pty raw|framed|ascii
# quadsim-fc binds a free port (or opens a pty) and names it in a file; quadsim is pointed
# at it with --set. Exits with quadsim's code (0: every expectation holds).
set -eu
quadsim=$1 fc=$2 scenario=$3 out=$4 transport=$5 protocol=$6
mkdir -p "$out"
rm -f "$out/port"
if [ "$transport" = udp ]; then
  link="{type: external, link: {protocol: $protocol, peer: \"127.0.0.1:9\"}}"
  "$fc" --scenario "$scenario" --set "controller=$link" --bind 127.0.0.1:0 --port-file "$out/port" --quiet &
else
  link="{type: external, link: {transport: serial, protocol: $protocol, device: /dev/null}}"
  "$fc" --scenario "$scenario" --set "controller=$link" --pty --port-file "$out/port" --quiet &
fi
fc_pid=$!
i=0
while [ ! -s "$out/port" ]; do
  i=$((i + 1)); [ $i -gt 200 ] && { kill $fc_pid; echo "quadsim-fc did not start" >&2; exit 3; }
  sleep 0.05
done
where=$(cat "$out/port")
if [ "$transport" = udp ]; then
  set -- --set "controller.link.peer=127.0.0.1:$where"
else
  set -- --set "controller={type: external, link: {transport: serial, protocol: $protocol, device: \"$where\"}}"
fi
rc=0
"$quadsim" run "$scenario" --quiet --out "$out/run" --set "controller=$link" "$@" || rc=$?
wait $fc_pid || true
exit $rc
