# SPDX-License-Identifier: BSD-3-Clause
# tools/mk/install.mk - make install, uninstall and test-install.
##@ Install
