# expected_files SOURCE_DIR: "MODE PATH" of every file of the install component dpfw (PATH
# relative to the root, sorted by path), the one list of check_install.sh and check_deb.sh. The
# vessel packages' files come from the source tree's packages. Sourced, not run.
expected_files() {
  local src=$1 pkg d f
  {
    printf '%s\n' "755 usr/bin/dpfw" "755 usr/bin/dpctl" "755 usr/bin/dpfw-keygen" "644 etc/dpfw/dpfw.json" \
      "644 usr/lib/systemd/system/dpfw.service" "644 usr/lib/sysusers.d/dpfw.conf" \
      "644 usr/share/dpfw/dp_can.dbc" "644 usr/share/doc/dpfw/README.md" \
      "644 usr/share/doc/dpfw/vessel-package.md" "644 usr/share/doc/dpfw/examples/80-dp-can0.network" \
      "644 usr/share/doc/dpfw/changelog.gz" "644 usr/share/doc/dpfw/copyright" \
      "644 usr/share/doc/dpfw/examples/80-dp-can1.network"
    for f in "$src"/firmware/config/vessels/paper_ship_76m/*; do echo "644 etc/dpfw/vessel/$(basename "$f")"; done
    for pkg in "$src"/firmware/config/vessels/*/package.json; do
      d=$(dirname "$pkg")
      for f in "$d"/*; do echo "644 usr/share/dpfw/vessels/$(basename "$d")/$(basename "$f")"; done
    done
  } | sort -k2
}
