#!/bin/sh
# A stand-in for one of the robot's programs in the `botlab robot` tests. Ignores the options
# botlab robot gives it (--lcm-url URL, --device D, ...) except its own:
#   --name NAME --record FILE   appends "start NAME" when it starts and "stop NAME" on SIGTERM
#   --behave run                runs until SIGTERM (default)
#   --behave crash-once:MARKER  the first time (no MARKER file yet) fails 0.5 s after starting
name=program; record=/dev/null; behave=run
while [ $# -gt 0 ]; do
  case "$1" in
    --name) name=$2; shift ;;
    --record) record=$2; shift ;;
    --behave) behave=$2; shift ;;
  esac
  shift
done
trap 'echo "stop $name" >> "$record"; exit 0' TERM
echo "start $name" >> "$record"
case "$behave" in
  crash-once:*)
    marker=${behave#crash-once:}
    if [ ! -e "$marker" ]; then
      touch "$marker"
      sleep 0.5
      echo "$name: lost its device" >&2
      exit 1
    fi ;;
esac
while :; do sleep 0.02; done
