# deps.mk - Debian packages, declared where they are used, installed by one macro.
#
# Each fragment names its packages in a group and declares the group's rule:
#
#   VVS_PKGS_lint := cppcheck clang-tidy python3
#   $(eval $(call vvs_deps,lint))          # defines `deps-lint`
#
# `deps-<group>` installs the group's missing packages (root on Debian;
# without root it lists what is missing and fails; on a system without dpkg
# it only names them).
# Installs use --no-install-recommends, so a group lists everything it uses,
# including what a package only recommends (gcc-aarch64-linux-gnu without
# libc6-dev-arm64-cross cannot compile a C file).  Packages of a foreign
# architecture (`libcmocka-dev:arm64`) enable it first.  Two installs never
# run at once (a lock file), so `make -j` is safe.  `make deps` installs every
# group in one apt run; `make deps-list` prints them.
VVS_DEPS_GROUPS :=

# $(call vvs_deps_install,packages): the recipe line that installs the missing ones
define vvs_deps_install
	@command -v dpkg-query >/dev/null || { echo "not Debian: make sure these are installed: $(sort $(1))"; exit 0; }; \
	missing=""; for p in $(sort $(1)); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || missing="$$missing $$p"; \
	done; \
	[ -n "$$missing" ] || exit 0; \
	if [ "$$(id -u)" != 0 ] || ! command -v apt-get >/dev/null; then \
	  echo "missing Debian packages:$$missing (install them, as root: make deps)"; exit 1; \
	fi; \
	echo "installing:$$missing"; \
	for a in $$(printf '%s\n' $$missing | sed -n 's/.*:\([a-z0-9]*\)$$/\1/p' | sort -u); do \
	  dpkg --print-foreign-architectures | grep -qx $$a || dpkg --add-architecture $$a || exit 1; \
	done; \
	flock -w 1200 /tmp/vvs-deps.lock sh -c 'apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq -o DPkg::Lock::Timeout=600 \
	  --no-install-recommends "$$@" >/dev/null' sh $$missing
endef

# $(call vvs_deps,group): the rule deps-<group> for $(VVS_PKGS_<group>)
define vvs_deps
VVS_DEPS_GROUPS += $(1)
.PHONY: deps-$(1)
deps-$(1):
	$$(call vvs_deps_install,$$(VVS_PKGS_$(1)))
endef

.PHONY: deps deps-list
deps:
	$(call vvs_deps_install,$(foreach g,$(VVS_DEPS_GROUPS),$(VVS_PKGS_$(g))))
deps-list:
	@$(foreach g,$(VVS_DEPS_GROUPS),echo "$(g): $(sort $(VVS_PKGS_$(g)))";)
