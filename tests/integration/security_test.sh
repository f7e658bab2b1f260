#!/usr/bin/env bash
# DDS Security end to end: `cairn security init`, cairnd and clients with --security, real
# processes, bounded in time.
#   security_test.sh CAIRN CAIRND SOURCE_DIR CASE
# local:     one machine, loopback profile: roles allowed and refused (and an operator whose
#            permissions predate reply topics per client, answered on the shared one), an intruder without
#            credentials and one from another CA get nothing
# refusals:  cairnd refuses to start on a missing file, a certificate of another CA, a tampered
#            permissions document, a key of another participant, an expired or not yet valid
#            certificate, permissions past their validity, and says which
# hosts:     test hosts (network namespaces, private bridge): operator, viewer and intruder on
#            other hosts than cairnd; a capture on the bridge holds no crater coordinate in clear
#            (and, as a control, does hold it when the same run is made without security)
# peers:     the same hosts, discovery by unicast only (--peer): the secured operator is
#            answered, the intruder is not, and no UDP datagram to a multicast address crosses the
#            bridge (Fast DDS 2.9's Discovery Server cannot carry secured discovery: docs/security.md)
# cyclone:   the same hosts, a path client written with Cyclone DDS (another vendor, its own DDS
#            Security plugins) and the credentials `cairn security add` issues: authenticated and
#            answered what cairn's own client is answered; without credentials it matches nothing.
#            Extra arguments: CYCLONE_PATH_CLIENT CYCLONE_SECURITY_PLUGIN_DIR
set -euo pipefail
source "$(dirname "$0")/../hosts/scaffold.sh"
CRATERS=$SRC/data/runway/craters.json
PATH_REQUEST=$SRC/docs/examples/path.json

"$CAIRN" security init "$WORK/sec" > /dev/null || fail "security init"
for role in server operator sensor viewer; do
  for f in cert.pem key.pem permissions.p7s identity_ca.pem permissions_ca.pem governance.p7s; do
    [ -s "$WORK/sec/$role/$f" ] || fail "$role/$f missing"
  done
  [ "$(stat -c %a "$WORK/sec/$role/key.pem")" = 600 ] || fail "$role/key.pem is not mode 0600"
done
[ "$(stat -c %a "$WORK/sec/ca/identity_ca.key")" = 600 ] || fail "CA key not mode 0600"
"$CAIRN" security add vehicle7 --role sensor --dir "$WORK/sec" > /dev/null || fail "security add"
if "$CAIRN" security add x --role admin --dir "$WORK/sec" 2> /dev/null; then fail "unknown role accepted"; fi
# An existing participant is not re-issued (its key and role replaced) unless asked to.
key_before=$(sha256sum < "$WORK/sec/server/key.pem")
if out=$("$CAIRN" security add server --role operator --dir "$WORK/sec" 2>&1); then fail "server silently re-issued as operator"; fi
grep -q -- "--replace" <<< "$out" || fail "no --replace hint: $out"
[ "$(sha256sum < "$WORK/sec/server/key.pem")" = "$key_before" ] || fail "the refused add changed server/key.pem"
"$CAIRN" security add vehicle7 --role sensor --dir "$WORK/sec" --replace > /dev/null || fail "security add --replace"
"$CAIRN" security init "$WORK/other" > /dev/null || fail "second CA"

start_cairnd() {  # [ON HOST] ARGS...: cairnd in the background, waits for "ready"
  local runner=()  # ip netns exec execs: $! is cairnd itself, so kill stops it
  if [ "$1" = on ]; then runner=(ip netns exec "${HOSTS_PREFIX}-$2"); shift 2; fi
  "${runner[@]}" "$CAIRND" --domain "$DOMAIN" "$@" > "$WORK/cairnd.log" 2>&1 &
  PIDS+=($!)
  for _ in $(seq 100); do grep -q "cairnd ready" "$WORK/cairnd.log" && return 0; sleep 0.1; done
  fail "cairnd did not start: $*"
}
query() {  # [on HOST] CMD...: bounded in time, output in q.json / q.err
  local runner=()
  if [ "$1" = on ]; then runner=(ip netns exec "${HOSTS_PREFIX}-$2"); shift 2; fi
  timeout 30 "${runner[@]}" "$@" > "$WORK/q.json" 2> "$WORK/q.err"
}

case $CASE in
  local)
    start_cairnd --security "$WORK/sec/server"
    query "$CAIRN" query --server --domain "$DOMAIN" --security "$WORK/sec/operator" "$PATH_REQUEST" ||
      fail "operator query: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "operator query not OK: $(head -c 300 "$WORK/q.json")"
    # An operator whose permissions were issued before reply topics per client (cairn/*/reply but
    # not cairn/*/reply/*) is refused its own reply topic and answered on the shared one.
    cp -r "$WORK/sec/operator" "$WORK/old-operator"
    grep -q '<topic>cairn/\*/reply/operator/\*</topic>' "$WORK/old-operator/permissions.xml" || fail "no per-client reply topics granted"
    sed -i 's|<topic>cairn/\*/reply/operator/\*</topic>|<topic>cairn/*/reply</topic>|' "$WORK/old-operator/permissions.xml"
    openssl smime -sign -text -in "$WORK/old-operator/permissions.xml" -out "$WORK/old-operator/permissions.p7s" \
      -signer "$WORK/sec/ca/permissions_ca.pem" -inkey "$WORK/sec/ca/permissions_ca.key" || fail "openssl smime"
    query env CAIRN_LOG_LEVEL=debug "$CAIRN" query --server --domain "$DOMAIN" --security "$WORK/old-operator" \
      "$PATH_REQUEST" || fail "operator with older permissions: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "older-permissions query not OK: $(head -c 300 "$WORK/q.json")"
    grep -q "replies of path on the shared topic only" "$WORK/q.err" ||
      fail "the older permissions granted a reply topic of its own: $(grep -i reply "$WORK/q.err" | head -5)"
    query "$CAIRN" world publish "$CRATERS" --version 2 --domain "$DOMAIN" --security "$WORK/sec/operator" ||
      fail "operator crater publication: $(cat "$WORK/q.err")"
    query "$CAIRN" query --server --domain "$DOMAIN" --security "$WORK/sec/viewer" "$PATH_REQUEST" ||
      fail "viewer query: $(cat "$WORK/q.err")"
    # The viewer may not publish crater sets: refused by access control, the world unchanged
    # (version 3 is still new to cairnd afterwards, so the viewer's version 9 never arrived).
    if query "$CAIRN" world publish "$CRATERS" --version 9 --domain "$DOMAIN" --security "$WORK/sec/viewer"; then
      fail "the viewer published a crater set"
    fi
    grep -q "access control" "$WORK/q.err" || fail "no access-control reason: $(cat "$WORK/q.err")"
    # ... and with --json, standard output holds only the JSON: Fast DDS's own refusal is on
    # standard error (it used to print errors into standard output).
    if query "$CAIRN" world publish "$CRATERS" --version 9 --domain "$DOMAIN" --security "$WORK/sec/viewer" --json; then
      fail "the viewer published a crater set"
    fi
    python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$WORK/q.json" || fail "stdout is not one JSON object: $(head -c 400 "$WORK/q.json")"
    grep -aq "topic not found in allow rule" "$WORK/q.err" || fail "Fast DDS's refusal is not on stderr: $(head -c 400 "$WORK/q.err")"
    query "$CAIRN" world publish "$CRATERS" --version 3 --domain "$DOMAIN" --security "$WORK/sec/operator" ||
      fail "version 3 refused after the viewer's attempt: $(cat "$WORK/q.err") $(head -c 300 "$WORK/q.json")"
    # A sensor may stream samples but not query.
    # (a ScanGraph: the world log also holds crater sets, which a sensor may not publish)
    query timeout 60 "$CAIRN" play "$SRC/data/external/octomap/spherical_scan.graph" --rate 0 --domain "$DOMAIN" \
      --security "$WORK/sec/vehicle7" || fail "sensor play: $(cat "$WORK/q.err")"
    if query "$CAIRN" query --server --domain "$DOMAIN" --security "$WORK/sec/vehicle7" "$PATH_REQUEST"; then
      fail "a sensor was answered a query"
    fi
    grep -q "access control" "$WORK/q.err" || fail "no access-control reason for the sensor: $(cat "$WORK/q.err")"
    # No credentials, or credentials from another CA: nothing.
    if query "$CAIRN" query --server --domain "$DOMAIN" --timeout-ms 3000 "$PATH_REQUEST"; then
      fail "an unauthenticated client was answered"
    fi
    if query "$CAIRN" query --server --domain "$DOMAIN" --timeout-ms 3000 --security "$WORK/other/operator" "$PATH_REQUEST"; then
      fail "a client of another CA was answered"
    fi
    if query "$CAIRN" world publish "$CRATERS" --version 8 --timeout 3 --domain "$DOMAIN"; then
      fail "an unauthenticated crater set was acknowledged"
    fi
    query "$CAIRN" world publish "$CRATERS" --version 4 --domain "$DOMAIN" --security "$WORK/sec/operator" ||
      fail "the intruder's version 8 reached cairnd"
    grep -qi "authentication\|handshake\|validate_remote" "$WORK/cairnd.log" ||
      fail "cairnd's log does not show the failed authentication"
    ;;
  refusals)
    refused() {  # DIR WORD: cairnd must refuse, naming WORD
      if timeout 20 "$CAIRND" --domain "$DOMAIN" --security "$1" > "$WORK/r.log" 2>&1; then fail "cairnd started with $1"; fi
      grep -q "$2" "$WORK/r.log" || fail "refusal of $1 does not say '$2': $(tail -3 "$WORK/r.log")"
    }
    cp -r "$WORK/sec/server" "$WORK/missing" && rm "$WORK/missing/permissions.p7s"
    refused "$WORK/missing" "permissions.p7s is missing"
    # Not-a-file in place of a security file is named as what it is, never "missing"; an
    # encrypted key is refused without prompting (stdin closed); an oversized document is refused
    # before it is parsed.
    cp -r "$WORK/sec/server" "$WORK/fifo" && rm "$WORK/fifo/key.pem" && mkfifo "$WORK/fifo/key.pem"
    refused "$WORK/fifo" "key.pem is not a regular file"
    cp -r "$WORK/sec/server" "$WORK/loop" && rm "$WORK/loop/key.pem" && ln -s key.pem "$WORK/loop/key.pem"
    refused "$WORK/loop" "Too many levels of symbolic links"
    cp -r "$WORK/sec/server" "$WORK/dirkey" && rm "$WORK/dirkey/key.pem" && mkdir "$WORK/dirkey/key.pem"
    refused "$WORK/dirkey" "key.pem is not a regular file"
    cp -r "$WORK/sec/server" "$WORK/encrypted"
    openssl pkey -in "$WORK/sec/server/key.pem" -aes256 -passout pass:secret -out "$WORK/encrypted/key.pem" || fail "openssl pkey"
    refused "$WORK/encrypted" "is encrypted" < /dev/null
    cp -r "$WORK/sec/server" "$WORK/huge" && head -c 3000000 /dev/zero >> "$WORK/huge/permissions.p7s"
    refused "$WORK/huge" "the limit is 1048576"
    cp -r "$WORK/sec/server" "$WORK/foreign" && cp "$WORK/other/server/cert.pem" "$WORK/other/server/key.pem" "$WORK/foreign/"
    refused "$WORK/foreign" "refused by the identity CA"
    cp -r "$WORK/sec/server" "$WORK/tampered" && sed -i 's|<topic>cairn/\*</topic>|<topic>*</topic>|' "$WORK/tampered/permissions.p7s"
    refused "$WORK/tampered" "does not verify"
    cp -r "$WORK/sec/server" "$WORK/wrongkey" && cp "$WORK/sec/viewer/key.pem" "$WORK/wrongkey/key.pem"
    refused "$WORK/wrongkey" "does not belong"
    # Certificates of the right CA outside their validity (issued with `openssl ca`, which takes
    # explicit dates; its policy keeps the subject O=Cairn, CN=server in the permissions' order),
    # and a permissions document signed by the right CA whose validity is over.
    mkdir -p "$WORK/ca-db" && touch "$WORK/ca-db/index.txt" && echo 01 > "$WORK/ca-db/serial"
    printf '[ca]\ndefault_ca = c\n[c]\ndatabase = %s/index.txt\nserial = %s/serial\nnew_certs_dir = %s\ndefault_md = sha256\npolicy = p\nunique_subject = no\n[p]\norganizationName = supplied\ncommonName = supplied\n' \
      "$WORK/ca-db" "$WORK/ca-db" "$WORK/ca-db" > "$WORK/ca-db/ca.cnf"
    dated() {  # NAME START END: the server folder with a certificate valid from START to END
      cp -r "$WORK/sec/server" "$WORK/$1"
      openssl req -new -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$WORK/$1/key.pem" \
        -subj "/O=Cairn/CN=server" -out "$WORK/$1.csr" 2> /dev/null
      openssl ca -batch -config "$WORK/ca-db/ca.cnf" -cert "$WORK/sec/ca/identity_ca.pem" -keyfile "$WORK/sec/ca/identity_ca.key" \
        -in "$WORK/$1.csr" -out "$WORK/$1/cert.pem" -startdate "$2" -enddate "$3" -notext 2> /dev/null || fail "openssl ca"
    }
    dated expired 20200101000000Z 20200201000000Z
    refused "$WORK/expired" "certificate has expired (valid from Jan  1 00:00:00 2020 GMT"
    dated early 20900101000000Z 20910101000000Z
    refused "$WORK/early" "certificate is not yet valid"
    dated current 20200101000000Z 20900101000000Z  # control: the same making, valid now, is accepted
    start_cairnd --security "$WORK/current"
    for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
    wait 2> /dev/null || true
    PIDS=()
    cp -r "$WORK/sec/server" "$WORK/stale"
    sed -i 's|<not_before>[^<]*</not_before><not_after>[^<]*</not_after>|<not_before>2020-01-01T00:00:00</not_before><not_after>2021-01-01T00:00:00</not_after>|' \
      "$WORK/stale/permissions.xml"
    openssl smime -sign -text -in "$WORK/stale/permissions.xml" -out "$WORK/stale/permissions.p7s" \
      -signer "$WORK/sec/ca/permissions_ca.pem" -inkey "$WORK/sec/ca/permissions_ca.key" || fail "openssl smime"
    refused "$WORK/stale" "is not valid now: valid from 2020-01-01T00:00:00 to 2021-01-01T00:00:00"
    # A domain the documents do not name (they stop at 230, the most Cyclone DDS 0.10 parses):
    # refused before Fast DDS fails to make the endpoints.
    if timeout 20 "$CAIRND" --domain 231 --security "$WORK/sec/server" > "$WORK/r.log" 2>&1; then fail "cairnd started on domain 231"; fi
    grep -q "DDS domain 231 is not among the domains .*governance.p7s names (0-230" "$WORK/r.log" ||
      fail "domain 231: $(tail -3 "$WORK/r.log")"
    ;;
  hosts)
        hosts_available || exit 77
    hosts_up server operator viewer intruder
    dep() { echo --profile deployment --interface "$(addr "$1")"; }
    capture() {  # FILE: raw frames on every port of the bridge until killed (a raw socket, like tcpdump)
      ip netns exec "${HOSTS_PREFIX}-br" python3 -c "
import socket, sys
s = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(3))
with open(sys.argv[1], 'wb') as f:
    while True: f.write(s.recv(65535)); f.flush()" "$1" &
      PIDS+=($!)
      # Capturing once the file exists (the socket is made first): a fixed 0.5 s was too short
      # for Python to start under load, and the control capture then missed the publication.
      for _ in $(seq 100); do [ -e "$1" ] && return 0; sleep 0.1; done
      fail "the capture on the bridge did not start"
    }
    # A crater vertex as the IDL puts it on the wire (little-endian double).
    needle=$(python3 -c "import json,struct; print(struct.pack('<d', json.load(open('$CRATERS'))['craters'][0][0][0]).hex())")
    holds() { python3 -c "import sys; sys.exit(0 if bytes.fromhex('$needle') in open('$1','rb').read() else 1)"; }

    # Control: without security the coordinate is on the wire in clear.
    start_cairnd on server $(dep server)
    capture "$WORK/clear.pcap"
    query on operator "$CAIRN" world publish "$CRATERS" --version 2 --domain "$DOMAIN" $(dep operator) ||
      fail "unsecured publication across hosts: $(cat "$WORK/q.err")"
    sleep 1
    holds "$WORK/clear.pcap" || fail "control: the coordinate is not found in an unsecured capture (the check is blind)"
    for p in "${PIDS[@]}"; do kill "$p" 2> /dev/null || true; done
    wait 2> /dev/null || true
    PIDS=()
    DOMAIN=$((DOMAIN + 1))

    start_cairnd on server $(dep server) --security "$WORK/sec/server"
    capture "$WORK/secure.pcap"
    query on operator "$CAIRN" world publish "$CRATERS" --version 2 --domain "$DOMAIN" $(dep operator) \
      --security "$WORK/sec/operator" || fail "operator publication across hosts: $(cat "$WORK/q.err")"
    query on operator "$CAIRN" query --server --domain "$DOMAIN" $(dep operator) --security "$WORK/sec/operator" \
      "$PATH_REQUEST" || fail "operator query across hosts: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "operator path not OK"
    query on viewer "$CAIRN" query --server --domain "$DOMAIN" $(dep viewer) --security "$WORK/sec/viewer" \
      "$PATH_REQUEST" || fail "viewer query across hosts: $(cat "$WORK/q.err")"
    if query on viewer "$CAIRN" world publish "$CRATERS" --version 9 --domain "$DOMAIN" $(dep viewer) \
      --security "$WORK/sec/viewer"; then fail "the viewer published craters across hosts"; fi
    if query on intruder "$CAIRN" query --server --domain "$DOMAIN" --timeout-ms 3000 $(dep intruder) "$PATH_REQUEST"; then
      fail "the intruder was answered"
    fi
    if query on intruder "$CAIRN" world publish "$CRATERS" --version 8 --timeout 3 --domain "$DOMAIN" $(dep intruder); then
      fail "the intruder's crater set was acknowledged"
    fi
    query on operator "$CAIRN" world publish "$CRATERS" --version 3 --domain "$DOMAIN" $(dep operator) \
      --security "$WORK/sec/operator" || fail "the intruder's or viewer's set reached cairnd"
    sleep 1
    [ "$(stat -c %s "$WORK/secure.pcap")" -gt 10000 ] || fail "the capture saw almost nothing"
    if holds "$WORK/secure.pcap"; then fail "a crater coordinate crossed the bridge in clear"; fi
    ! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
    ;;
  peers)
    hosts_available || exit 77
    hosts_up server operator intruder
    # The hosts keep their multicast route: a participant announcing by multicast shows on the bridge.
    bridge_capture "$WORK/peers.cap"
    uni() { echo --profile deployment --interface "$(addr "$1")" --peer "$2"; }
    start_cairnd on server $(uni server "$(addr operator)") --security "$WORK/sec/server"
    query on operator "$CAIRN" world publish "$CRATERS" --version 2 --domain "$DOMAIN" $(uni operator "$(addr server)") \
      --security "$WORK/sec/operator" || fail "operator publication by unicast discovery: $(cat "$WORK/q.err")"
    query on operator "$CAIRN" query --server --domain "$DOMAIN" $(uni operator "$(addr server)") \
      --security "$WORK/sec/operator" "$PATH_REQUEST" || fail "operator query by unicast discovery: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "operator path not OK"
    if query on intruder "$CAIRN" query --server --domain "$DOMAIN" --timeout-ms 3000 $(uni intruder "$(addr server)") \
      "$PATH_REQUEST"; then fail "the intruder was answered"; fi
    grep -q "failed authentication" "$WORK/cairnd.log" || fail "cairnd did not log the intruder's failed authentication"
    sleep 0.5
    python3 - "$WORK/peers.cap" <<'PY' || fail "multicast on the bridge, or the capture saw nothing"
import sys
data = open(sys.argv[1], 'rb').read()
frames, multicast, i = 0, 0, 0
while i + 4 <= len(data):
    n = int.from_bytes(data[i:i + 4], 'little'); frame = data[i + 4:i + 4 + n]; i += 4 + n
    if len(frame) < 34 or frame[12:14] != b'\x08\x00': continue  # IPv4 only
    frames += 1
    # UDP to a multicast address (the kernel's own IGMP reports at link-up are not DDS's)
    if frame[14 + 9] == 17 and 224 <= frame[14 + 16] <= 239: multicast += 1
print(f"{frames} IPv4 frames on the bridge, {multicast} UDP datagrams to multicast addresses")
sys.exit(0 if frames > 20 and multicast == 0 else 1)
PY
    ! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
    ;;
  cyclone)
    CYCLONE_CLIENT=${5:?the Cyclone path client}
    CYCLONE_SECURITY=${6:?the folder of the Cyclone DDS Security plugins}
    hosts_available || exit 77
    hosts_up server operator intruder
    # docs/security.md's recipe: Cyclone's own plugins, the participant's folder as it is issued.
    cyclone_config() {  # ADDR PEER [CREDENTIALS_DIR]
      local sec="" L=$CYCLONE_SECURITY
      if [ -n "${3:-}" ]; then
        sec="<Security><Authentication>
  <Library path=\"$L/libdds_security_auth.so\" initFunction=\"init_authentication\" finalizeFunction=\"finalize_authentication\"/>
  <IdentityCertificate>file:$3/cert.pem</IdentityCertificate><IdentityCA>file:$3/identity_ca.pem</IdentityCA>
  <PrivateKey>file:$3/key.pem</PrivateKey></Authentication>
<AccessControl>
  <Library path=\"$L/libdds_security_ac.so\" initFunction=\"init_access_control\" finalizeFunction=\"finalize_access_control\"/>
  <PermissionsCA>file:$3/permissions_ca.pem</PermissionsCA><Governance>file:$3/governance.p7s</Governance>
  <Permissions>file:$3/permissions.p7s</Permissions></AccessControl>
<Cryptographic>
  <Library path=\"$L/libdds_security_crypto.so\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/>
</Cryptographic></Security>"
      fi
      # Cyclone's whole trace (discovery, the handshake's state machine) beside the test's logs, so
      # that a failing run can be read afterwards (CAIRN_KEEP_FAILED keeps it).
      # (appended: a client that joins again as a new participant reopens the file)
      local trace="<Tracing><Verbosity>finest</Verbosity><OutputFile>$WORK/cyclone-$(date +%s.%N).trace</OutputFile><AppendToFile>true</AppendToFile></Tracing>"
      echo "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface address=\"$1\"/></Interfaces>
<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>
<Peers><Peer address=\"$2\"/></Peers></Discovery>$sec$trace</Domain></CycloneDDS>"
    }
    start_cairnd on server --profile deployment --interface "$(addr server)" --security "$WORK/sec/server" --log-level debug
    # The paper's example (docs/examples/path.json), asked by cairn's own client for comparison.
    query on operator "$CAIRN" query --server --domain "$DOMAIN" --profile deployment --interface "$(addr operator)" \
      --peer "$(addr server)" --security "$WORK/sec/operator" "$PATH_REQUEST" || fail "cairn operator: $(cat "$WORK/q.err")"
    expected=$(json "$WORK/q.json" "repr(d['length'])")
    read -r sx sy gx gy radius < <(json "$PATH_REQUEST" "' '.join(map(repr, d['start'] + d['goal'] + [d['robot_radius']]))")
    CYCLONEDDS_URI=$(cyclone_config "$(addr operator)" "$(addr server)" "$WORK/sec/operator") \
      query on operator "$CYCLONE_CLIENT" "$DOMAIN" cyclone-1 "$sx" "$sy" "$gx" "$gy" "$radius" 20 operator ||
      fail "the secured Cyclone operator was not answered OK: $(cat "$WORK/q.err" "$WORK/q.json")"
    read -r id status length points message < "$WORK/q.json"
    [ "$id" = cyclone-1 ] && [ "$status" = 0 ] || fail "Cyclone reply: $(cat "$WORK/q.json")"
    python3 -c "import sys; sys.exit(0 if float('$length') == float('$expected') and $points >= 2 else 1)" ||
      fail "Cyclone's path length $length ($points points) is not cairn's $expected"
    grep -q "authenticated" "$WORK/cairnd.log" || fail "cairnd's log shows no authentication"
    # ... on its own topic, named by its certificate as Cyclone announced it (cairnd's debug log)
    grep -qE "reply 'cyclone-1' written on cairn/path/reply/operator/[0-9a-f]{24} " \
      "$WORK/cairnd.log" || fail "the Cyclone client's reply was not written on its own topic: $(grep cyclone-1 "$WORK/cairnd.log")"
    # The same client without credentials, from another host: no cairnd endpoint matches it.
    if CYCLONEDDS_URI=$(cyclone_config "$(addr intruder)" "$(addr server)") \
      query on intruder "$CYCLONE_CLIENT" "$DOMAIN" cyclone-2 "$sx" "$sy" "$gx" "$gy" "$radius" 5; then
      fail "an unauthenticated Cyclone client was answered: $(cat "$WORK/q.json")"
    fi
    grep -q "no cairnd matched" "$WORK/q.err" || fail "the unauthenticated Cyclone client: $(cat "$WORK/q.err")"
    # ... and with a viewer's credentials from another CA: refused at authentication.
    if CYCLONEDDS_URI=$(cyclone_config "$(addr intruder)" "$(addr server)" "$WORK/other/viewer") \
      query on intruder "$CYCLONE_CLIENT" "$DOMAIN" cyclone-3 "$sx" "$sy" "$gx" "$gy" "$radius" 5; then
      fail "a Cyclone client of another CA was answered: $(cat "$WORK/q.json")"
    fi
    grep -q "failed authentication" "$WORK/cairnd.log" || fail "cairnd did not log the failed authentication"
    ! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
    ;;
  apart)
    # Operators kept apart: each operator's replies go to topics named by its certificate's common
    # name (cairn/<query>/reply/<name>/<GUID prefix>), and its permissions grant it only its own.
    PROBE=${5:?the Fast DDS reader probe}
    hosts_available || exit 77
    hosts_up server alice bob
    for who in alice bob; do "$CAIRN" security add "$who" --role operator --dir "$WORK/sec" > /dev/null || fail "add $who"; done
    # bob as `cairn security add` issued operators before: every reply topic, and the shared one.
    cp -r "$WORK/sec/bob" "$WORK/bob-before"
    sed -i 's|<topic>cairn/\*/reply/bob/\*</topic>|<topic>cairn/*/reply</topic><topic>cairn/*/reply/*</topic>|' \
      "$WORK/bob-before/permissions.xml"
    grep -q '<topic>cairn/\*/reply/\*</topic>' "$WORK/bob-before/permissions.xml" || fail "bob's grant not found"
    openssl smime -sign -text -in "$WORK/bob-before/permissions.xml" -out "$WORK/bob-before/permissions.p7s" \
      -signer "$WORK/sec/ca/permissions_ca.pem" -inkey "$WORK/sec/ca/permissions_ca.key" || fail "openssl smime"
    dep() { echo --profile deployment --interface "$(addr "$1")"; }
    start_cairnd on server $(dep server) --security "$WORK/sec/server" --log-level debug
    # alice asks the paper's example again and again from one process, until the probes are done:
    # its reply topic lives that long, and cairnd's debug log names it.
    # (ip netns exec execs timeout, which passes a SIGTERM on: $! is what to stop)
    ip netns exec "${HOSTS_PREFIX}-alice" timeout 120 "$CAIRN" query --server --domain "$DOMAIN" $(dep alice) \
      --security "$WORK/sec/alice" --repeat 10000000 "$PATH_REQUEST" > "$WORK/alice.json" 2> "$WORK/alice.err" &
    alice=$!
    PIDS+=($alice)
    topic=""
    for _ in $(seq 150); do
      topic=$(grep -oE "cairn/path/reply/alice/[0-9a-f]{24}" "$WORK/cairnd.log" | head -1) && [ -n "$topic" ] && break
      sleep 0.1
    done
    [ -n "$topic" ] || fail "cairnd made no reply topic named for alice"
    # bob may read neither alice's topic nor the shared one: Fast DDS's access control refuses
    # the reader (bob's permissions, signed by the permissions CA, do not name them).
    if on bob "$PROBE" "$DOMAIN" "$WORK/sec/bob" "$topic" 2 > "$WORK/probe.out" 2> "$WORK/probe.err"; then
      fail "bob read alice's reply topic: $(cat "$WORK/probe.out")"
    fi
    # (Fast DDS logs its refusal on standard output)
    grep -q "^refused: no reader of $topic" "$WORK/probe.out" && grep -q "$topic topic not found in allow rule" "$WORK/probe.out" ||
      fail "bob's reader of $topic: $(cat "$WORK/probe.out" "$WORK/probe.err")"
    if on bob "$PROBE" "$DOMAIN" "$WORK/sec/bob" cairn/path/reply 1 > "$WORK/probe.out" 2> /dev/null; then
      fail "bob read the shared reply topic: $(cat "$WORK/probe.out")"
    fi
    # Control: with the grants operators had before, the same reader is made and reads alice's
    # replies (what keeping them apart prevents; the probe is not blind).
    # (within 60 s: discovery and the handshakes take seconds on a loaded machine; 4 s was short once)
    on bob "$PROBE" "$DOMAIN" "$WORK/bob-before" "$topic" 60 > "$WORK/probe.out" 2> /dev/null ||
      fail "bob's reader with the former grants: $(cat "$WORK/probe.out")"
    read -r _ _ _ _ leaked _ < <(grep "^reader of $topic made" "$WORK/probe.out")
    [ "${leaked:-0}" -gt 0 ] || fail "control: the former grants read none of alice's replies ($(cat "$WORK/probe.out"))"
    kill "$alice" 2> /dev/null || fail "alice's queries stopped before the probes were done: $(cat "$WORK/alice.err")"
    wait "$alice" 2> /dev/null || true
    # alice is answered (its own client sees nothing amiss).
    query on alice "$CAIRN" query --server --domain "$DOMAIN" $(dep alice) --security "$WORK/sec/alice" "$PATH_REQUEST" ||
      fail "alice's query: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "alice's path not OK"
    # bob is answered, on its own topic. (Not "(1 readers matched)": that count is the writer's
    # matched status read after the write, and under DDS Security it read 0 once for a reader the
    # routes had seen matched and that did receive the reply.)
    query on bob "$CAIRN" query --server --domain "$DOMAIN" $(dep bob) --security "$WORK/sec/bob" "$PATH_REQUEST" ||
      fail "bob's own query: $(cat "$WORK/q.err")"
    grep -q '"status": "OK"' "$WORK/q.json" || fail "bob's path not OK"
    for _ in $(seq 50); do
      grep -aqE "reply 'paper-test-case' written on cairn/path/reply/bob/[0-9a-f]{24} " "$WORK/cairnd.log" && break
      sleep 0.1
    done
    grep -aqE "reply 'paper-test-case' written on cairn/path/reply/bob/[0-9a-f]{24} " "$WORK/cairnd.log" ||
      fail "bob's reply was not written on its own topic: $(grep -a "cairn/path/reply/bob" "$WORK/cairnd.log" | tail -3)"
    echo "alice's topic $topic: bob refused; with the former grants bob read $(grep "^reader of" "$WORK/probe.out")"
    ! ip -o addr | grep -q "$HOSTS_NET\." || fail "the test subnet leaked into the root namespace"
    ;;
  *) fail "unknown case $CASE" ;;
esac
echo "ok: $CASE"
