# shellcheck shell=bash
# Sourced by deploy/netns/run.sh and bench/dds/loss_bench.sh: packet loss on a link of a
# network namespace, with netem where the kernel has it and HTB + BPF where it does not.

# htb_class NS DEV CLASSID: a class that never limits what passes.
htb_class() {
  tc -n "$1" class add dev "$2" parent 1: classid "$3" htb rate 10gbit burst 1m cburst 1m quantum 1514
}
# add_loss NS DEV: LOSS % of the packets DEV sends are dropped. netem where the kernel has
# it (tc qdisc ... netem loss); else the same with what every kernel with HTB has: a class
# whose queue holds nothing (pfifo limit 0), and a classic-BPF classifier that sends a
# packet there when the kernel's random number (ld rand) is below LOSS % of 2^32.
LOSS_METHOD=""
add_loss() {
  if tc -n "$1" qdisc add dev "$2" root netem loss "$LOSS%" 2> /dev/null; then
    LOSS_METHOD=netem
    return
  fi
  local k
  k=$(awk -v p="$LOSS" 'BEGIN { printf "%d", p / 100 * 4294967296 }')
  # ld rand; jge k ? ret 0 (no match: class 1:1) : ret -1 (the filter's class, 1:2: dropped)
  if ! { tc -n "$1" qdisc add dev "$2" root handle 1: htb default 1 &&
         htb_class "$1" "$2" 1:1 && htb_class "$1" "$2" 1:2 &&
         tc -n "$1" qdisc add dev "$2" parent 1:2 handle 2: pfifo limit 0 &&
         tc -n "$1" filter add dev "$2" parent 1: protocol all prio 1 \
           bpf bytecode "4,32 0 0 4294963256,53 0 1 $k,6 0 0 0,6 0 0 4294967295" classid 1:2; }; then
    echo "netns: cannot make packet loss: this kernel has neither sch_netem nor sch_htb + cls_bpf" >&2
    exit 2
  fi
  LOSS_METHOD="htb + bpf: no sch_netem in this kernel"
}
# loss_text NS DEV: "D of N packets dropped (P %)" on DEV so far (netem, or the drop class).
loss_text() {
  tc -n "$1" -s qdisc show dev "$2" | awk '
    /^qdisc/ { q = $2 " " $3 }
    /Sent/ { gsub(/[(),]/, " ")
             if (q ~ /^netem/ || q ~ /^htb 1:/) sent = $4
             if (q ~ /^netem/ || q ~ /^pfifo 2:/) drop = $7 }
    END { n = sent + drop; printf "%d of %d packets dropped (%.1f %%)", drop, n, n ? 100 * drop / n : 0 }'
}
