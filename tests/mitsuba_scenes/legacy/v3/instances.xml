<?xml version="1.0" encoding="utf-8"?>
<!-- v0.6/instances.xml in Mitsuba 3 syntax: the mixture as a blendbsdf, maxSmoothAngle 0 as
     face normals, the MLT integrator as path tracing (the same expected image). -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="5"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="to_world">
			<lookat origin="0, 1.5, 4" target="0, 0.4, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<bsdf type="blendbsdf" id="mixed">
		<float name="weight" value="0.75"/>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.2, 0.2"/>
		</bsdf>
		<bsdf type="plastic">
			<rgb name="diffuse_reflectance" value="0.2, 0.3, 0.7"/>
		</bsdf>
	</bsdf>

	<shape type="shapegroup" id="pyramids">
		<shape type="obj">
			<string name="filename" value="../../meshes/pyramid.obj"/>
			<boolean name="face_normals" value="true"/>
			<ref id="mixed"/>
		</shape>
	</shape>

	<shape type="instance">
		<ref id="pyramids"/>
		<transform name="to_world">
			<translate x="-0.8"/>
		</transform>
	</shape>
	<shape type="instance">
		<ref id="pyramids"/>
		<transform name="to_world">
			<rotate y="1" angle="45"/>
			<translate x="0.8"/>
		</transform>
	</shape>

	<shape type="obj">
		<string name="filename" value="../../meshes/pyramid.obj"/>
		<boolean name="flip_tex_coords" value="false"/>
		<transform name="to_world">
			<scale value="0.5"/>
			<translate z="1"/>
		</transform>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<emitter type="point">
		<point name="position" x="1" y="3" z="2"/>
		<rgb name="intensity" value="12"/>
	</emitter>
</scene>
