# Convenience wrapper around dev.sh (which needs only bash).
.PHONY: run test slow install
install:
	bash scripts/install.sh
run:
	bash dev.sh run
test:
	bash dev.sh test
slow:
	bash dev.sh slow
