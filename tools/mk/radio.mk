# tools/mk/radio.mk - the radio models (host_sim/radio.h) measured:
#
#   make radio-table [RADIO_SEEDS=5]   urban6 and grid12 under each model
#                                      against the disk (README "Radio models")
RADIO_SEEDS ?= 5
EXTRA_PHONY += radio-table
radio-table: sim-build ## urban6 and grid12 under each radio model vs the disk (RADIO_SEEDS seeds): the README table
	@tools/radio-table.sh $(BUILD) $(RADIO_SEEDS)
