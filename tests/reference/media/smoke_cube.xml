<?xml version="1.0" encoding="utf-8"?>
<!-- A heterogeneous medium for tests/media.rs: a smoke grid (smoke.vol, 16³ voxels, written by
     render_media_references.py - -write-smoke) in a cube behind a null boundary, over a diffuse
     floor, lit by an area light. Reference: render_media_references.py smoke_cube (Mitsuba
     3.5.0, scalar_rgb, volpath). -->
<scene version="3.0.0">
	<integrator type="volpath">
		<integer name="max_depth" value="12"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="40"/>
		<transform name="to_world">
			<lookat origin="0, 1.3, 4.2" target="0, 0.6, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="64"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="64"/>
			<integer name="height" value="48"/>
			<rfilter type="box"/>
			<string name="pixel_format" value="rgb"/>
		</film>
	</sensor>

	<medium type="heterogeneous" id="smoke">
		<volume name="sigma_t" type="gridvolume">
			<string name="filename" value="smoke.vol"/>
			<transform name="to_world">
				<scale value="1.4"/>
				<translate x="-0.7" y="0" z="-0.7"/>
			</transform>
		</volume>
		<rgb name="albedo" value="0.9, 0.8, 0.6"/>
		<float name="scale" value="1.5"/>
		<phase type="hg">
			<float name="g" value="0.3"/>
		</phase>
	</medium>

	<shape type="cube">
		<transform name="to_world">
			<scale value="0.7"/>
			<translate x="0" y="0.7" z="0"/>
		</transform>
		<bsdf type="null"/>
		<ref name="interior" id="smoke"/>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.6, 0.6, 0.6"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<scale value="3"/>
			<translate x="0" y="0" z="-1.5"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.5, 0.3, 0.2"/>
		</bsdf>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.6" y="0.6"/>
			<rotate x="1" angle="90"/>
			<translate x="0.3" y="2.4" z="0.2"/>
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0, 0, 0"/>
		</bsdf>
		<emitter type="area">
			<rgb name="radiance" value="12, 12, 12"/>
		</emitter>
	</shape>
</scene>
