"""`acdc refine` argument errors come back as one line and exit code 2."""

import pytest

from acdc_drake.cli import main


@pytest.mark.parametrize(
    "argv,message",
    [
        (["refine", "--pose", "1,2", "--description", "x"], "--pose"),
        (["refine", "--pose", "1,2,1,0", "--oracle", "reference_view"], "--target_pose"),
        (["refine", "--pose", "1,2,1,0", "--oracle", "description"], "--description"),
    ],
)
def test_bad_arguments_exit_2_with_one_line(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
