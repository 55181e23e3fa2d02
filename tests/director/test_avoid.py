"""What a person excluded reaches every waypoint as descriptions refinement turns away from."""


def test_every_waypoint_avoids_what_the_person_excluded():
    from types import SimpleNamespace

    from acdc_drake.director.shots import avoid_description
    from acdc_drake.director.system import initial_waypoints

    assert avoid_description("kitchen") == "a view of the kitchen"
    assert avoid_description("bathroom 2") == avoid_description("bathroom")  # an instance avoids as its kind
    assert avoid_description("sofa") == "a sofa"
    waypoint = SimpleNamespace(description="a wide view of the dining room", position=[1.0, 2.0, 1.5], yaw=0.0,
                               shot=None, frame_index=3)
    plan = SimpleNamespace(shot_list=SimpleNamespace(excluded=["kitchen", "sofa", "kitchen"]),
                           waypoints=[waypoint, waypoint])
    out = initial_waypoints(plan)
    assert [w.avoid for w in out] == [["a view of the kitchen", "a sofa"]] * 2
    plan.shot_list.excluded = []
    assert initial_waypoints(plan)[0].avoid == []
